#!/usr/bin/env bash
# One pursuit over ROS: world, coordinator, N robots and the recorder as separate
# processes; writes runs/<timestamp>/ (bag/, summary.json, episode.png, params.yaml,
# logs/) and runs/latest. Options: scripts/run_pursuit.sh --help
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ ! -f "$root/env.sh" ]; then
  echo "run_pursuit.sh: no env.sh; run scripts/setup.sh (or make run) first" >&2
  exit 1
fi
# shellcheck disable=SC1091
. "$root/env.sh"
exec python -m pursuit_bringup.launch_pursuit "$@"
