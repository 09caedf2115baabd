//! The two coupling nodes of the CDS (`eye_arm_coupling`, `arm_hand_coupling`), one kind:
//! `ξ̃_slave = E[ξ_slave | Ψ(ξ_master)]` for every master state (seed 002 §3.2, Algorithm 1).

pub mod core;
pub mod shell;
