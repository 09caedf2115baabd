# One object class as seen by vision_segmentation (seed 002, section 3.4).
uint8 STATUS_OK = 0
uint8 STATUS_NOT_SEEN = 1
uint8 STATUS_SEEN_ONE_CAMERA = 2
uint8 STATUS_CAMERAS_DISAGREE = 3
uint8 STATUS_NO_CAMERA_POSE = 4
uint8 STATUS_CUE_DISAGREEMENT = 5
uint8 STATUS_BAD_IMAGE = 6

std_msgs/Header header
# Object class label from the vision parameters, e.g. "target", "obstacle".
string label
uint8 status
string status_text

# Blob centroids in Cartesian image coordinates [px] (u right, v down) and blob areas [px^2].
bool seen_left
bool seen_right
float64[2] centroid_left
float64[2] centroid_right
float64 blob_area_left
float64 blob_area_right
# Right camera: centroid minus principal point [px]; the eye DS state xi_e.
float64[2] retinal_error
# Triangulated position in the root frame [m]; valid only when status is STATUS_OK.
geometry_msgs/Point position
float64 confidence
bool fixated
