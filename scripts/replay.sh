#!/usr/bin/env bash
# Replay a recorded run, no ROS needed: an animated GIF, the episode figure, the summary.
#   scripts/replay.sh RUN [--gif FILE] [--png FILE] [--summary] [--stride N] [--fps F]
# RUN is a bag (runs/<stamp>/bag), its run folder, or a headless episode.json (or its
# --out folder).
# Options: scripts/replay.sh --help
# shellcheck source-path=SCRIPTDIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ -f "$root/env.sh" ]; then
  # shellcheck source=lib/load_env.sh
  . "$root/scripts/lib/load_env.sh"
  pursuit_load_env "$root" replay.sh
else
  # No set-up here: the ROS-free packages straight from the source tree.
  src="$root/src"
  export PYTHONPATH="$src/pursuit_bringup:$src/pursuit_sim:$src/pursuit_predator:$src/pursuit_coordinator${PYTHONPATH:+:$PYTHONPATH}"
  # What the replay imports, the ROS-free cores' own needs (pandas, mlxtend) and --gif's
  # progress bar (tqdm) included.
  missing=$(python3 - <<'PY'
import importlib
def broken(name):  # imported, not only found: a broken install counts as missing
    try:
        importlib.import_module(name)
    except Exception:
        return True
    return False
needed = ("rosbags", "matplotlib", "numpy", "scipy", "pandas", "mlxtend", "tqdm")
print(" ".join(m for m in needed if broken(m)))
PY
)
  if [ -n "$missing" ]; then
    echo "replay.sh: python3 lacks (or cannot import) $missing; run scripts/setup.sh, or" \
      "pip install -c $root/requirements/lock.txt $missing" >&2
    exit 1
  fi
fi
exec python3 -m pursuit_bringup.script_entry replay "$@"
