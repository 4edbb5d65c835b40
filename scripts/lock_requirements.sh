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
  "$tmp/venv/bin/pip" freeze --all | grep -vE '^(pip)=='
} > "$here/requirements/lock.txt"
echo "wrote requirements/lock.txt ($(grep -vc '^#' "$here/requirements/lock.txt") pins)"
