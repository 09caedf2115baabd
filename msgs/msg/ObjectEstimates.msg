# All object classes of one stereo pair; header.stamp is the images' stamp.
std_msgs/Header header
cds_reach_msgs/ObjectEstimate[] objects
