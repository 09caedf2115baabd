//! The DDS participant: domain from `ROS_DOMAIN_ID`, socket buffers sized for images.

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
}

/// `ROS_DOMAIN_ID`, or 0 when unset (ros2-client itself always uses 0).
pub fn domain_id_from_env() -> Result<u16, DomainError> {
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(s) if s.trim().is_empty() => Ok(0),
        Ok(s) => s.trim().parse::<u16>().ok().filter(|d| *d <= 232).ok_or(DomainError::BadDomainId(s)),
    }
}

/// A ros2-client context on `domain` with large socket buffers.
pub fn context_on(domain: u16) -> Result<Context, DomainError> {
    // ros2-client checks ROS_DISTRO against the distribution it was built for (Jazzy);
    // a venv without a sourced ROS has none, which is not an error here.
    if std::env::var_os("ROS_DISTRO").is_none() {
        std::env::set_var("ROS_DISTRO", "jazzy");
    }
    let participant = DomainParticipantBuilder::new(domain)
        .socket_receive_buffer_size(SOCKET_BUFFER_BYTES)
        .socket_send_buffer_size(SOCKET_BUFFER_BYTES)
        .build()
        .map_err(|e| DomainError::Participant { domain, reason: e.to_string() })?;
    Context::from_domain_participant(participant)
        .map_err(|e| DomainError::Participant { domain, reason: format!("{e:?}") })
}

/// A context on the domain of `ROS_DOMAIN_ID`.
pub fn context_from_env() -> Result<Context, DomainError> {
    context_on(domain_id_from_env()?)
}
