#!/usr/bin/env bash
# ros_run.sh PKG EXE [ARGS...]: run one node the ROS way.
# With a ros2 command (a real ROS 2 Jazzy install, workspace sourced): `ros2 run`.
# Without one (ROS from PyPI wheels, as here): the same executable that colcon installed
# in install/PKG/lib/PKG/, with the same arguments. `exec` either way, so the node is
# this process (signals reach it, its PID is the one the launcher watches).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
pkg=$1 exe=$2
shift 2
# --help of a node script that names itself (PURSUIT_NODE_SCRIPT; the group node has its
# own argparse help): its header, and where its parameters are listed.
if [ -n "${PURSUIT_NODE_SCRIPT:-}" ] && { [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; }; then
  grep '^# ' "$PURSUIT_NODE_SCRIPT" | sed 's/^# //'
  echo "Runs: ros2 run $pkg $exe [--ros-args ...] (or install/$pkg/lib/$pkg/$exe)."
  echo "Parameters: docs/parameters.md (every one, with its default and meaning); an"
  echo "example file: src/pursuit_bringup/config/pursuit_params.yaml (--params-file)."
  exit 0
fi
# shellcheck source=load_env.sh
. "$root/scripts/lib/load_env.sh"
pursuit_load_env "$root" "$(basename "${PURSUIT_NODE_SCRIPT:-$0}")"
if command -v ros2 >/dev/null 2>&1; then
  exec ros2 run "$pkg" "$exe" "$@"
fi
bin="$root/install/$pkg/lib/$pkg/$exe"
if [ ! -x "$bin" ]; then
  echo "$(basename "$0"): $bin is not built; run scripts/setup.sh first" >&2
  exit 1
fi
exec "$bin" "$@"
