//! The DDS participant: domain from `ROS_DOMAIN_ID`, the addresses it announces from
//! `ROS_AUTOMATIC_DISCOVERY_RANGE`, socket buffers sized for images.

use std::net::IpAddr;

use ros2_client::Context;
use rustdds::DomainParticipantBuilder;
use thiserror::Error;

/// Socket buffer request for every RustDDS socket [bytes]. Two 230 KB images per
/// camera period arrive as one burst of UDP datagrams; the kernel's default
/// receive buffer (212 992 bytes here) cannot hold one image. The kernel clamps
/// the request to `net.core.rmem_max`; see `cds_reach bench transport`.
pub const SOCKET_BUFFER_BYTES: usize = 8 * 1024 * 1024;

#[derive(Debug, Error)]
pub enum DomainError {
    #[error("ROS_DOMAIN_ID=`{0}` is not a domain id (0..=232)")]
    BadDomainId(String),
    #[error("cannot create the DDS participant on domain {domain}: {reason}")]
    Participant { domain: u16, reason: String },
    #[error(
        "ROS_AUTOMATIC_DISCOVERY_RANGE=`{0}` is not one of SUBNET, LOCALHOST, SYSTEM_DEFAULT \
         (OFF is not supported: RustDDS has no static peer list here)"
    )]
    BadDiscoveryRange(String),
}

/// Which of this host's addresses the participant announces as its unicast locators and
/// joins multicast on: ROS 2 Jazzy's `ROS_AUTOMATIC_DISCOVERY_RANGE` (and the older
/// `ROS_LOCALHOST_ONLY=1`, which means [`DiscoveryRange::Localhost`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiscoveryRange {
    /// The ROS 2 default: every non-loopback IPv4 address of an interface that is up, or
    /// loopback when there is none.
    ///
    /// Not loopback beside them: Fast DDS sends every datagram to each unicast locator a
    /// reader announces, so a reader announcing `127.0.0.1` and the host's LAN address gets
    /// each fragment twice. RustDDS 0.15.1 then starts a new reassembly for the duplicate
    /// of a sample's last fragment, which never completes; after 128 of them a reliable
    /// reader evicts every new reassembly and receives nothing for the next ~10 s
    /// (docs/upstream/rustdds_reliable_fragment_reassembly.md).
    Subnet,
    /// Loopback only: peers on this host. Writers then size their datagrams by the
    /// loopback MTU (64 KiB) instead of the LAN's.
    Localhost,
    /// Whatever RustDDS announces by itself: every address, loopback included.
    SystemDefault,
}

impl DiscoveryRange {
    /// Reads `ROS_AUTOMATIC_DISCOVERY_RANGE`, then `ROS_LOCALHOST_ONLY`; [`Self::Subnet`]
    /// when neither is set.
    pub fn from_env() -> Result<Self, DomainError> {
        let range = std::env::var("ROS_AUTOMATIC_DISCOVERY_RANGE").unwrap_or_default();
        let localhost_only = std::env::var("ROS_LOCALHOST_ONLY").is_ok_and(|v| v.trim() == "1");
        Self::parse(&range, localhost_only)
    }

    fn parse(range: &str, localhost_only: bool) -> Result<Self, DomainError> {
        match range.trim().to_ascii_uppercase().as_str() {
            "" if localhost_only => Ok(Self::Localhost),
            "" | "SUBNET" => Ok(Self::Subnet),
            "LOCALHOST" => Ok(Self::Localhost),
            "SYSTEM_DEFAULT" => Ok(Self::SystemDefault),
            _ => Err(DomainError::BadDiscoveryRange(range.to_string())),
        }
    }

    /// The addresses to announce, from this host's interfaces; `None`: RustDDS's own choice.
    pub fn addresses(self) -> Option<Vec<IpAddr>> {
        self.addresses_among(&host_ipv4_addresses())
    }

    /// As [`Self::addresses`] among `host` (`(address, is_loopback)` of interfaces that are up).
    fn addresses_among(self, host: &[(IpAddr, bool)]) -> Option<Vec<IpAddr>> {
        let pick =
            |loopback: bool| -> Vec<IpAddr> { host.iter().filter(|(_, l)| *l == loopback).map(|(a, _)| *a).collect() };
        match self {
            Self::SystemDefault => None,
            Self::Localhost => Some(vec![IpAddr::from([127, 0, 0, 1])]),
            Self::Subnet => Some(pick(false)).filter(|a| !a.is_empty()),
        }
    }
}

/// The IPv4 addresses of this host's interfaces that are up, with whether each is loopback.
fn host_ipv4_addresses() -> Vec<(IpAddr, bool)> {
    use nix::net::if_::InterfaceFlags;
    let Ok(addrs) = nix::ifaddrs::getifaddrs() else {
        return Vec::new();
    };
    addrs
        .filter(|a| a.flags.contains(InterfaceFlags::IFF_UP))
        .filter_map(|a| {
            let ip = a.address.as_ref()?.as_sockaddr_in()?.ip();
            Some((IpAddr::V4(ip), a.flags.contains(InterfaceFlags::IFF_LOOPBACK)))
        })
        .collect()
}

/// `ROS_DOMAIN_ID`, or 0 when unset (ros2-client itself always uses 0).
pub fn domain_id_from_env() -> Result<u16, DomainError> {
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(s) if s.trim().is_empty() => Ok(0),
        Ok(s) => s.trim().parse::<u16>().ok().filter(|d| *d <= 232).ok_or(DomainError::BadDomainId(s)),
    }
}

/// A ros2-client context on `domain` with large socket buffers, announcing the addresses of
/// [`DiscoveryRange::from_env`].
pub fn context_on(domain: u16) -> Result<Context, DomainError> {
    // ros2-client checks ROS_DISTRO against the distribution it was built for (Jazzy);
    // a venv without a sourced ROS has none, which is not an error here.
    if std::env::var_os("ROS_DISTRO").is_none() {
        std::env::set_var("ROS_DISTRO", "jazzy");
    }
    let mut builder = DomainParticipantBuilder::new(domain)
        .socket_receive_buffer_size(SOCKET_BUFFER_BYTES)
        .socket_send_buffer_size(SOCKET_BUFFER_BYTES);
    if let Some(addresses) = DiscoveryRange::from_env()?.addresses() {
        builder = builder.with_only_networks(addresses);
    }
    let participant = builder.build().map_err(|e| DomainError::Participant { domain, reason: e.to_string() })?;
    Context::from_domain_participant(participant)
        .map_err(|e| DomainError::Participant { domain, reason: format!("{e:?}") })
}

/// A context on the domain of `ROS_DOMAIN_ID`.
pub fn context_from_env() -> Result<Context, DomainError> {
    context_on(domain_id_from_env()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HOST: [(IpAddr, bool); 3] = [
        (IpAddr::V4(std::net::Ipv4Addr::new(127, 0, 0, 1)), true),
        (IpAddr::V4(std::net::Ipv4Addr::new(192, 0, 2, 2)), false),
        (IpAddr::V4(std::net::Ipv4Addr::new(10, 1, 0, 7)), false),
    ];

    #[test]
    fn the_discovery_range_is_read_as_ros_2_jazzy_reads_it() {
        assert_eq!(DiscoveryRange::parse("", false).ok(), Some(DiscoveryRange::Subnet));
        assert_eq!(DiscoveryRange::parse("", true).ok(), Some(DiscoveryRange::Localhost));
        assert_eq!(DiscoveryRange::parse("localhost", false).ok(), Some(DiscoveryRange::Localhost));
        // ROS_AUTOMATIC_DISCOVERY_RANGE wins over the older ROS_LOCALHOST_ONLY
        assert_eq!(DiscoveryRange::parse("SUBNET", true).ok(), Some(DiscoveryRange::Subnet));
        assert_eq!(DiscoveryRange::parse("SYSTEM_DEFAULT", false).ok(), Some(DiscoveryRange::SystemDefault));
        for bad in ["OFF", "LAN", "1"] {
            let e = DiscoveryRange::parse(bad, false).unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains("SUBNET"), "{e}");
        }
    }

    #[test]
    fn the_subnet_range_announces_the_lan_addresses_and_not_loopback() {
        let lan = DiscoveryRange::Subnet.addresses_among(&HOST).expect("a filter");
        assert_eq!(lan, vec![HOST[1].0, HOST[2].0]);
        // a host with loopback only keeps RustDDS's own choice (loopback)
        assert_eq!(DiscoveryRange::Subnet.addresses_among(&HOST[..1]), None);
        assert_eq!(DiscoveryRange::Localhost.addresses_among(&HOST), Some(vec![HOST[0].0]));
        assert_eq!(DiscoveryRange::SystemDefault.addresses_among(&HOST), None);
    }

    #[test]
    fn this_host_has_a_loopback_address() {
        assert!(host_ipv4_addresses().iter().any(|(a, l)| *l && a.is_loopback()), "{:?}", host_ipv4_addresses());
    }
}
