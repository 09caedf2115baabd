//! `vision_segmentation`: stereo colour segmentation of the iCub's eye cameras (seed 002
//! §3.4) as a ROS 2 node. The controller's only source of object positions.
//!
//! Takes `/icub/cam/{left,right}/image_raw` (or, with `image_transport: compressed`,
//! `image_raw/compressed`) (+ `camera_info`) and `/icub/joint_states`
//! (camera poses from the head kinematics at the images' stamp); publishes
//! `/vision/objects` (cds_reach_msgs/ObjectEstimates) once per stereo pair. Object classes
//! and colours are ROS parameters (`config/vision_segmentation.yaml`); the pipeline's
//! sizes and thresholds are `config/vision_pipeline.yaml`. With no completed stereo pair for
//! `image_timeout` seconds (no images, one camera dead, stamps that never pair) it publishes
//! every class as not seen, never a stale position.

fn main() {
    if let Err(e) = cds_reach::nodes::vision_segmentation::shell::run() {
        eprintln!("vision_segmentation: {e:#}");
        std::process::exit(1);
    }
}
