#!/usr/bin/env bash
# Run the test suite (the README's test command runs this through `make test`).
# Arguments go to pytest, e.g. `scripts/test.sh -m unit` or `scripts/test.sh -k capture`.
# pytest's "no tests collected" (exit 5) is a failure here: a suite that runs nothing
# must not pass.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ ! -f "$root/env.sh" ]; then
  echo "test.sh: no env.sh; run scripts/setup.sh (or make test) first" >&2
  exit 1
fi
# shellcheck disable=SC1091
. "$root/env.sh"
cd "$root"
python -m pytest "$@"
status=$?
if [ "$status" -eq 5 ]; then
  echo "test.sh: pytest collected no tests" >&2
  exit 1
fi
exit "$status"
