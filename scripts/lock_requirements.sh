#!/usr/bin/env bash
# Re-resolve requirements/requirements.in into the exact pins of requirements/lock.txt,
# in a throw-away venv, so the lock always describes a venv that was really installed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3.11 -m venv "$tmp/venv"
"$tmp/venv/bin/pip" install --quiet --upgrade pip
"$tmp/venv/bin/pip" install --quiet -r "$here/requirements/requirements.in"
{
  echo "# Exact pins of requirements/requirements.in; made by scripts/lock_requirements.sh."
  # Only real distributions (.dist-info): the ROS wheels also ship egg-info folders of
  # the packages inside them (rclpy, std_msgs, ...), which pip freeze would list but no
  # index serves.
  "$tmp/venv/bin/python" - <<'PY'
from importlib.metadata import distributions
pins = {
    f"{d.metadata['Name']}=={d.version}"
    for d in distributions()
    if str(d._path).endswith(".dist-info") and d.metadata["Name"].lower() != "pip"
}
print("\n".join(sorted(pins, key=str.lower)))
PY
} > "$here/requirements/lock.txt"
echo "wrote requirements/lock.txt ($(grep -vc '^#' "$here/requirements/lock.txt") pins)"
