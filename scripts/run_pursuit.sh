#!/usr/bin/env bash
# One pursuit over ROS: world, coordinator, N robots and the recorder as separate
# processes; writes runs/<timestamp>/ (bag/, summary.json, episode.png, params.yaml,
# logs/) and runs/latest. Options: scripts/run_pursuit.sh --help
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=lib/load_env.sh
. "$root/scripts/lib/load_env.sh"
pursuit_load_env "$root" run_pursuit.sh
exec python3 -m pursuit_bringup.script_entry run_pursuit "$@"
