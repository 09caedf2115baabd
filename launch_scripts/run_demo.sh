#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, and runs `cds_reach demo`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash launch_scripts/setup.sh
# cargo's own progress on the terminal (the first build takes minutes); set -e stops on a failed build
cargo build --release --locked --bins
exec ./target/release/cds_reach demo "$@"
