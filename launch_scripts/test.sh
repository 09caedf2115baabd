#!/usr/bin/env bash
# The README's test command: installs what is missing (launch_scripts/setup.sh), then
# runs every test: unit tests, real DDS between processes, a real ROS 2 Jazzy rclpy peer,
# bags read back by third-party readers.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash launch_scripts/setup.sh
command -v cargo >/dev/null || { echo "cargo not found: install Rust (rustup)" >&2; exit 1; }
# Tests that open DDS pick their own ROS_DOMAIN_ID; none inherits the caller's.
unset ROS_DOMAIN_ID
# The build's own output is long: keep its tail, or every error line when it fails.
log="$(mktemp)"
if ! cargo build --all-targets --locked >"$log" 2>&1; then
  grep -A 15 '^error' "$log" | head -n 200 >&2 || true
  tail -n 20 "$log" >&2
  df -h . >&2
  exit 1
fi
tail -n 3 "$log"
rm -f "$log"
df -h . | tail -n 1
# every test binary runs, so that one failure does not hide the results of the others
cargo test --locked --no-fail-fast -- --test-threads=2
