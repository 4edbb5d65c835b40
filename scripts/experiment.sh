#!/usr/bin/env bash
# Headless runs (no ROS): the same cores as the ROS graph, in one process, full speed.
#   scripts/experiment.sh run [run options] [--json]   one episode; its summary
# Options: scripts/experiment.sh run --help
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=lib/load_env.sh
. "$root/scripts/lib/load_env.sh"
pursuit_load_env "$root" experiment.sh
command=${1:-}
case "$command" in
  run) shift; exec python3 -m pursuit_bringup.headless "$@" ;;
  ""|-h|--help) sed -n '2,4p' "$0"; exit 0 ;;
  *) echo "experiment.sh: unknown command '$command' (allowed: run)" >&2; exit 2 ;;
esac
