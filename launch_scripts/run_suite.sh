#!/usr/bin/env bash
# Starts the whole suite by hand (the processes `cds_reach demo` starts, each node its own
# process with its config/<node>.yaml), until Ctrl-C.
# Usage: bash launch_scripts/run_suite.sh [scene.yaml] [extra planner --ros-args]
# Watch it from rclpy / Foxglove on the same ROS_DOMAIN_ID; record with `cds_reach bag record`.
# The process list is `cds_reach suite`'s (src/launch.rs): `cds_reach suite --print-commands` shows it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scene="${1:-config/scenes/default.yaml}"
shift || true
bash launch_scripts/setup.sh
cargo build --release --locked --bins
exec ./target/release/cds_reach suite "$scene" -- "$@"
