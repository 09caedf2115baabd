#!/usr/bin/env bash
# Installs every native and Python dependency of cds_reach into the checkout itself:
#   .venv/    Python venv: ROS 2 Jazzy rclpy + message packages + interface build tools,
#             third-party bag readers, MuJoCo 3.17.0, reference peers for benchmarks.
#   .mujoco/  a folder with a `libmujoco.so` link to the venv's MuJoCo library, for
#             mujoco-rs (MUJOCO_DYNAMIC_LINK_DIR, set in .cargo/config.toml).
#   .venv/    also gets cds_reach_msgs built for rclpy (msgs/).
# Idempotent: a stamp file records what was installed; a second run takes ~1 s.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
venv="$root/.venv"
stamp="$venv/.cds_reach_setup"
req="$root/launch_scripts/requirements.txt"
want="$(cat "$req" launch_scripts/setup.sh $(ls msgs/msg/*.msg msgs/CMakeLists.txt msgs/package.xml msgs/cmake/* msgs_fallback/*/msg/*.msg msgs_fallback/*/CMakeLists.txt msgs_fallback/*/package.xml 2>/dev/null) | sha256sum | cut -d' ' -f1)"

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] && [ -e "$root/.mujoco/libmujoco.so" ]; then
  exit 0
fi

say() { printf '[setup] %s\n' "$*" >&2; }
fail() { printf '[setup] ERROR: %s\n' "$*" >&2; exit 1; }

py="${PYTHON:-python3}"
command -v "$py" >/dev/null || fail "python3 not found"
"$py" -c 'import sys; assert sys.version_info[:2] == (3, 11), sys.version' 2>/dev/null \
  || fail "ROS 2 Jazzy wheels need CPython 3.11; found $("$py" --version 2>&1)"

# Native packages from Debian: OSMesa for offscreen camera rendering.
if [ ! -e /usr/lib/x86_64-linux-gnu/libOSMesa.so.8 ] && command -v apt-get >/dev/null; then
  say "installing Debian packages (libosmesa6)"
  export DEBIAN_FRONTEND=noninteractive
  (apt-get update -qq && apt-get install -y -qq libosmesa6 >/dev/null) \
    || fail "apt-get could not install libosmesa6 (is the Debian registry reachable?)"
fi

if [ ! -x "$venv/bin/python" ]; then
  say "creating venv $venv"
  "$py" -m venv "$venv"
fi
say "installing Python packages (launch_scripts/requirements.txt)"
"$venv/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip >/dev/null 2>&1 || true
"$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req" \
  || fail "pip could not install launch_scripts/requirements.txt (is PyPI reachable?)"

# MuJoCo link folder for mujoco-rs.
lib="$("$venv/bin/python" - <<'PY'
import glob, os, mujoco
d = os.path.dirname(mujoco.__file__)
libs = sorted(glob.glob(os.path.join(d, "libmujoco.so*")))
print(libs[0] if libs else "")
PY
)"
[ -n "$lib" ] || fail "the mujoco wheel has no libmujoco.so"
mkdir -p "$root/.mujoco"
ln -sf "$lib" "$root/.mujoco/libmujoco.so"
ln -sf "$lib" "$root/.mujoco/$(basename "$lib")"

# An interface package built for rclpy into the venv: build_interfaces NAME SOURCE_DIR.
build_interfaces() {
  say "building $1 for rclpy"
  local build="$root/target/msgs_build/$1"
  rm -rf "$build"
  mkdir -p "$build"
  export CMAKE_PREFIX_PATH="$venv" AMENT_PREFIX_PATH="$venv"
  PATH="$venv/bin:$PATH" cmake -S "$2" -B "$build" -DCMAKE_INSTALL_PREFIX="$venv" \
      -DPython3_EXECUTABLE="$venv/bin/python" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >"$build.log" 2>&1 \
    && PATH="$venv/bin:$PATH" cmake --build "$build" -j2 >>"$build.log" 2>&1 \
    && PATH="$venv/bin:$PATH" cmake --install "$build" >>"$build.log" 2>&1 \
    || { tail -40 "$build.log" >&2; fail "$1 did not build (log: $build.log)"; }
}

# cds_reach_msgs for rclpy.
rm -rf "$root/target/msgs_build"
[ -f msgs/package.xml ] && build_interfaces cds_reach_msgs msgs
# Standard packages the wheels lack (msgs_fallback/: tf2_msgs), only where Python has none.
for pkg in msgs_fallback/*/; do
  name="$(basename "$pkg")"
  if ! "$venv/bin/python" -c "import $name.msg" 2>/dev/null || [ -f "$venv/share/$name/cds_reach_fallback" ]; then
    build_interfaces "$name" "$pkg"
    touch "$venv/share/$name/cds_reach_fallback"
  fi
done
echo "$want" > "$stamp"
say "done"
