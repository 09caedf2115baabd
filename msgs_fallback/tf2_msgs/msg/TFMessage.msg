# The transforms of /tf and /tf_static (tf2_msgs/msg/TFMessage of ROS 2 Jazzy).
geometry_msgs/TransformStamped[] transforms
