"""ROS 2 launch file of the suite, for users with a ROS 2 Jazzy install:

    ros2 launch launch/cds_reach.launch.py scene:=config/scenes/human_obs4.yaml

Starts the binaries of `cargo build --release --bins` (target/release/) as separate
processes, as `cds_reach demo` and `launch_scripts/run_suite.sh` do.
"""
import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.substitutions import LaunchConfiguration

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release")


def node(name, *ros_args):
    cmd = [os.path.join(BIN, name)]
    if ros_args:
        cmd += ["--ros-args", *ros_args]
    return ExecuteProcess(cmd=cmd, cwd=ROOT, output="screen", name=name)


def generate_launch_description():
    scene = LaunchConfiguration("scene")
    margin = LaunchConfiguration("margin")
    sim_time = ("-p", "use_sim_time:=true")
    return LaunchDescription([
        DeclareLaunchArgument("scene", default_value="config/scenes/default.yaml"),
        DeclareLaunchArgument("margin", default_value="0.05", description="planner cylinder margin [m]"),
        ExecuteProcess(cmd=[os.path.join(BIN, "icub_sim"), "--ros-args", "-p", ["scene:=", scene]],
                       cwd=ROOT, output="screen", name="icub_sim"),
        node("vision_segmentation", *sim_time, "--params-file", os.path.join(ROOT, "config", "vision_segmentation.yaml")),
        ExecuteProcess(cmd=[os.path.join(BIN, "forward_planner"), "--ros-args", *sim_time, "-p", ["margin:=", margin]],
                       cwd=ROOT, output="screen", name="forward_planner"),
        node("gaze_ds", *sim_time),
        node("eye_arm_coupling"),
        node("arm_ds", *sim_time),
        node("arm_hand_coupling"),
        node("hand_ds", *sim_time),
    ])
