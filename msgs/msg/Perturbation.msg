# Ask icub_sim to move a scene object at once (seed 002 section 4.2 perturbations).
std_msgs/Header header
# The scene object's name, e.g. "target".
string object
# Displacement in the root frame [m].
geometry_msgs/Vector3 displacement
