# An object on the predicted reach, tagged by forward_planner (seed 002, section 3.3).
uint8 TAG_NONE = 0
uint8 TAG_CERTAIN = 1
uint8 TAG_LIKELY = 2
uint8 SIDE_ANTERIOR = 0
uint8 SIDE_VENTRAL = 1

std_msgs/Header header
string label
uint8 tag
uint8 side
# Obstacle position and the via point (intermediary target) that passes it, root frame [m].
geometry_msgs/Point obstacle_position
geometry_msgs/Point via_point
# Smallest distance between the predicted palm path and the obstacle [m].
float64 clearance
