#!/usr/bin/env bash
# Starts the whole suite by hand (the processes `cds_reach demo` starts), each node its own
# process, until Ctrl-C. Usage: bash launch_scripts/run_suite.sh [scene.yaml] [extra planner --ros-args]
# Watch it from rclpy / Foxglove on the same ROS_DOMAIN_ID; record with `cds_reach bag record`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scene="${1:-config/scenes/default.yaml}"
shift || true
bash launch_scripts/setup.sh
cargo build --release --locked --bins 2>&1 | tail -n 1
bin=./target/release
margin=$(sed -n 's/^planner_margin: *\([0-9.]*\).*/\1/p' "$scene")
pids=()
trap 'kill -INT "${pids[@]}" 2>/dev/null; wait' INT TERM EXIT
"$bin/icub_sim" --ros-args -p "scene:=$scene" & pids+=($!)
"$bin/vision_segmentation" --ros-args -p use_sim_time:=true --params-file config/vision_segmentation.yaml & pids+=($!)
"$bin/forward_planner" --ros-args -p use_sim_time:=true ${margin:+-p margin:=$margin} "$@" & pids+=($!)
"$bin/gaze_ds" --ros-args -p use_sim_time:=true & pids+=($!)
"$bin/eye_arm_coupling" & pids+=($!)
"$bin/arm_ds" --ros-args -p use_sim_time:=true & pids+=($!)
"$bin/arm_hand_coupling" & pids+=($!)
"$bin/hand_ds" --ros-args -p use_sim_time:=true & pids+=($!)
wait
