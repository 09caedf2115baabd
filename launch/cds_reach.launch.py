"""ROS 2 launch file of the suite, for users with a ROS 2 Jazzy install:

    ros2 launch launch/cds_reach.launch.py scene:=config/scenes/human_obs4.yaml

Starts the binaries of `cargo build --release --bins` (target/release/) as separate
processes, each with its config/<node>.yaml: the process list of `cds_reach suite`
(src/launch.rs), which `cds_reach demo` and `launch_scripts/run_suite.sh` start too. The
planner's margin is the scene's `planner_margin` unless `margin:=` is given.
"""
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release")


def suite_commands(scene, margin="", cds_reach=os.path.join(BIN, "cds_reach")):
    """Each node's command line, as `cds_reach suite --print-commands` gives it."""
    args = [cds_reach, "suite", scene, "--print-commands"]
    if margin:
        args += ["--margin", margin]
    out = subprocess.run(args, cwd=ROOT, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def generate_launch_description():
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
    from launch.substitutions import LaunchConfiguration

    def processes(context):
        scene = LaunchConfiguration("scene").perform(context)
        margin = LaunchConfiguration("margin").perform(context)
        return [
            ExecuteProcess(cmd=cmd, cwd=ROOT, output="screen", name=os.path.basename(cmd[0]))
            for cmd in suite_commands(scene, margin)
        ]

    return LaunchDescription([
        DeclareLaunchArgument("scene", default_value="config/scenes/default.yaml"),
        DeclareLaunchArgument("margin", default_value="", description="planner cylinder margin [m] ('' = the scene's)"),
        OpaqueFunction(function=processes),
    ])
