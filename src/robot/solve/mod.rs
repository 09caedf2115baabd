//! Solvers on the iCub's chains: one damped least-squares step, palm-position IK with a
//! rest posture, gaze fixation.

pub mod dls;
pub mod gaze;
pub mod palm_ik;
