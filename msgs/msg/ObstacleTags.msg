# forward_planner's view of the reach: tags of all objects and the predicted palm path.
std_msgs/Header header
cds_reach_msgs/ObstacleTag[] obstacles
geometry_msgs/Point[] predicted_path
