#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, and runs `cds_reach demo`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash launch_scripts/setup.sh
cargo build --release --locked --bins 2>&1 | tail -n 2
exec ./target/release/cds_reach demo "$@"
