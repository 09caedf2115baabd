#!/usr/bin/env bash
# The paper's system on COUNT seeded random scenes (target uniform in the 15 cm cube of
# config/scenes/random.yaml, drawn again within the scene's `clearance` of the obstacle;
# obstacle as the scene places it), one `cds_reach demo` each;
# prints one line per run and the success and contact statistics.
#   bash launch_scripts/random_study.sh [COUNT=20] [SCENE=config/scenes/random.yaml] [OUT=out/random_study]
set -euo pipefail
cd "$(dirname "$0")/.."
count=${1:-20}
scene=${2:-config/scenes/random.yaml}
out=${3:-out/random_study}
bin=target/debug/cds_reach
[ -x "$bin" ] || cargo build --locked --bins
mkdir -p "$out"
for seed in $(seq "${FIRST_SEED:-1}" $(( ${FIRST_SEED:-1} + count - 1 ))); do
  "$bin" demo --scene "$scene" --seed "$seed" --timeout 16 --headless --out "$out" | sed -n 1p
done
.venv/bin/python - "$out" <<'PY'
import json, pathlib, sys
runs = sorted(pathlib.Path(sys.argv[1]).glob("*_seed*_*/report.json"))
reports = [json.loads(p.read_text()) for p in runs]
ok = sum(r["success"] for r in reports)
contacts = sum(r["obstacle_contact"] for r in reports)
grasps = [r["time_to_grasp_s"] for r in reports if r["time_to_grasp_s"] is not None]
print(f"{len(reports)} runs: {ok} succeeded ({100 * ok / max(len(reports), 1):.0f} %), "
      f"{contacts} with obstacle contact, time to grasp "
      + (f"{min(grasps):.2f}–{max(grasps):.2f} s" if grasps else "-"))
for p, r in zip(runs, reports):
    print(f"  {p.parent.name}: {'ok ' if r['success'] else 'FAIL'} {r['reason']}")
PY
