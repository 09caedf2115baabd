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
    /// The ROS 2 default, reachable from the LAN: RustDDS's own choice, every address of
    /// the host, loopback included.
    ///
    /// A Fast DDS publisher on this host then sends every datagram to both the loopback and
    /// the LAN locator, and RustDDS 0.15.1's reliable reader of its fragmented samples
    /// (images, > 64 KB) stops after 128 of them
    /// (docs/upstream/rustdds_reliable_fragment_reassembly.md): use [`Self::Localhost`] for
    /// that. Announcing the LAN addresses alone avoids the duplicates but makes RustDDS
    /// send same-host user data by multicast on the LAN interface, which every participant
    /// of the domain receives (measured: a bystander's CPU 0.56 → 1.05 s beside 240 images;
    /// the closed-loop suite no longer kept up), so it is not offered.
    Subnet,
    /// Loopback only: peers on this host. Fast DDS sends once, the datagrams are sized by
    /// the loopback MTU (64 KiB instead of the LAN's), and there is no multicast.
    Localhost,
    /// Whatever RustDDS announces by itself (the same as [`Self::Subnet`]).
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

    /// The addresses to announce; `None`: RustDDS's own choice.
    pub fn addresses(self) -> Option<Vec<IpAddr>> {
        match self {
            Self::Subnet | Self::SystemDefault => None,
            Self::Localhost => Some(vec![IpAddr::from([127, 0, 0, 1])]),
        }
    }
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

/// Whether nobody is on `domain`: a participant of its own listens for `listen` and hears no
/// reader or writer of anyone else (every ROS 2 node has some: `/rosout`, its parameter
/// services).
pub fn is_quiet(domain: u16, listen: std::time::Duration) -> Result<bool, DomainError> {
    let mut builder = DomainParticipantBuilder::new(domain);
    if let Some(addresses) = DiscoveryRange::from_env()?.addresses() {
        builder = builder.with_only_networks(addresses);
    }
    let participant = builder.build().map_err(|e| DomainError::Participant { domain, reason: e.to_string() })?;
    std::thread::sleep(listen);
    Ok(participant.discovered_writers().is_empty() && participant.discovered_readers().is_empty())
}

/// The first quiet domain of `candidates` (each listened to for `listen`).
pub fn first_quiet(
    candidates: impl IntoIterator<Item = u16>,
    listen: std::time::Duration,
) -> Result<Option<u16>, DomainError> {
    for d in candidates {
        if is_quiet(d, listen)? {
            return Ok(Some(d));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn localhost_announces_loopback_only_and_the_others_leave_it_to_rustdds() {
        assert_eq!(DiscoveryRange::Localhost.addresses(), Some(vec![IpAddr::from([127, 0, 0, 1])]));
        assert_eq!(DiscoveryRange::Subnet.addresses(), None);
        assert_eq!(DiscoveryRange::SystemDefault.addresses(), None);
    }
}
