#!/usr/bin/env bash
# Headless runs (no ROS): the same cores as the ROS graph, in one process, full speed.
#   scripts/experiment.sh run [run options] [--json]   one episode; its summary
# Options: scripts/experiment.sh run --help
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ ! -f "$root/env.sh" ]; then
  echo "experiment.sh: no env.sh; run scripts/setup.sh first" >&2
  exit 1
fi
# shellcheck disable=SC1091
. "$root/env.sh"
command=${1:-}
case "$command" in
  run) shift; exec python -m pursuit_bringup.headless "$@" ;;
  ""|-h|--help) sed -n '2,4p' "$0"; exit 0 ;;
  *) echo "experiment.sh: unknown command '$command' (allowed: run)" >&2; exit 2 ;;
esac
