# The current visuomotor target and hand goal (seed 002, section 3.3): a reach is a sequence of
# segments, one per via point, then the target.
uint8 KIND_VIA_POINT = 0
uint8 KIND_TARGET = 1
# After a via point: the palm to the approach point in line with the grasp pose, gaze on the
# target, hand open (when the straight way on would cut back through the obstacle).
uint8 KIND_APPROACH = 2
# The planner gave the reach up (the target unseen past its deadline, or out of the arm's
# reach; `reason` says which): the gaze holds, the arm stops, the hand keeps its posture,
# until a segment of another kind follows.
uint8 KIND_STOP = 3

std_msgs/Header header
uint32 index
uint8 kind
# Label of the object the gaze must fixate, and its position in the root frame [m].
string visual_target_label
geometry_msgs/Point visual_target
# Goal palm position in the root frame [m] and hand configuration (9 joints) [rad].
geometry_msgs/Point hand_goal
float64[] hand_configuration
bool final_segment
# The palm frame the arm turns the hand toward in this segment (root frame): the grasp's, from
# the side the planner chose. All zeros: none given (the arm keeps its own hand_orientation).
geometry_msgs/Quaternion hand_orientation
# Why the planner stopped the reach (KIND_STOP); empty otherwise.
string reason
