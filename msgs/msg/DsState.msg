# State of one dynamical system of the coupled eye-arm-hand model (seed 002, Algorithm 1).
# eye:  state = retinal error of the visual target [px, px] (right camera), attractor 0
# arm:  state = palm centre minus goal palm position [m, m, m] in the root frame, attractor 0
# hand: state = 9 hand joints minus the grasp / passing configuration [rad], attractor 0
std_msgs/Header header

# Which system: "eye", "arm" or "hand".
string ds_name
# The state xi, its velocity xi_dot as commanded by the DS, and the coupling's desired state
# xi_tilde (empty for a master DS without coupling input).
float64[] state
float64[] velocity
float64[] desired
# The attractor in task coordinates (e.g. the goal palm position in the root frame for the arm).
float64[] attractor
# Progress towards the attractor: 0 at the start of the segment, 1 at the attractor.
float64 phase
# |state| below the node's tolerance; for the hand also the measured fingers at rest (the grip made).
bool attractor_reached
# Index of the task segment (/planner/segment) this state belongs to.
uint32 segment_index
