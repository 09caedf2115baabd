# What the simulator knows and the controller must not use: for tests and reports only.
std_msgs/Header header
# Scene objects by name, their poses in the root frame.
string[] object_names
geometry_msgs/Pose[] object_poses
# The right palm frame (r_hand) in the root frame.
geometry_msgs/Pose palm_pose
# Current contacts as "body_a|body_b" pairs (robot and scene bodies).
string[] contacts
# Grasp truth: thumb and at least one opposing finger on the target, target upright.
bool target_grasped
bool target_upright
# Grasped and off the table: not touching it, its base at least 5 mm above the table top.
bool target_held
# Any contact of hand or arm with an obstacle since the start (and the count of steps with one).
bool obstacle_touched
uint32 obstacle_contact_steps
# Least distance now between the right arm's collision shapes (shoulder to fingertips) and
# any obstacle's [m], negative when they interpenetrate; NaN without an obstacle; at most 0.5.
float64 arm_obstacle_distance
# Perturbations that have happened so far.
uint32 perturbations
# The physics diverged (MuJoCo found a non-finite or huge state): the simulator holds the last
# good state, sim time stops; what happened and when, empty while the physics is sound.
bool diverged
string divergence
