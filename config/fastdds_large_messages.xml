<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile for rclpy peers of cds_reach (camera-sized messages from RustDDS).
     RustDDS reaches Fast DDS over UDP only (no shared memory), and one 320x240 rgb8 image
     (230 KB) is larger than the kernel's default socket receive buffer (rmem_default,
     212992 bytes) that Fast DDS uses unless told otherwise. Use it with
       export FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/fastdds_large_messages.xml
     The kernel clamps the request to net.core.rmem_max. -->
<profiles xmlns="http://www.eprosima.com">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp_large_buffers</transport_id>
      <type>UDPv4</type>
      <receiveBufferSize>8388608</receiveBufferSize>
      <sendBufferSize>8388608</sendBufferSize>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="cds_reach_default" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>shm</transport_id>
        <transport_id>udp_large_buffers</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
