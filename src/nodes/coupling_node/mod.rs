//! The two coupling nodes of the CDS (`eye_arm_coupling`, `arm_hand_coupling`), one kind:
//! `ξ̃_slave = E[ξ_slave | Ψ(ξ_master)]` for every master state (seed 002 §3.2, Algorithm 1).

pub mod core;
pub mod shell;

pub use shell::CouplingNode;

/// `eye_arm_coupling`: `ξ̃a = E[ξa | Ψ(ξe)]` for every `/cds/eye_state`, on `/cds/arm_desired`.
pub const EYE_ARM: CouplingNode = CouplingNode {
    name: "eye_arm_coupling",
    master_topic: "cds/eye_state",
    slave_topic: "cds/arm_desired",
    slave_name: "arm",
    default_model: "config/models/eye_arm_coupling.yaml",
};

/// `arm_hand_coupling`: `ξ̃h = E[ξh | Ψ(ξa)]` for every `/cds/arm_state`, on `/cds/hand_desired`.
pub const ARM_HAND: CouplingNode = CouplingNode {
    name: "arm_hand_coupling",
    master_topic: "cds/arm_state",
    slave_topic: "cds/hand_desired",
    slave_name: "hand",
    default_model: "config/models/arm_hand_coupling.yaml",
};
