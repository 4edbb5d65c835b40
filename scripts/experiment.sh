#!/usr/bin/env bash
# Headless runs (no ROS): the same cores as the ROS graph, in one process, full speed.
#   scripts/experiment.sh run [run options] [--json]   one episode; its summary
#   scripts/experiment.sh train --motion joint|factored --episodes N --seed S --out FILE
#                                                      train a Q-learning policy
#   scripts/experiment.sh fig2|fig3|table3|all [--seeds N] [--jobs J] [--out DIR] [--quick]
#                                                      the paper's experiments
#   scripts/experiment.sh report --out DIR             figures and report.md from DIR's CSVs
# Options: scripts/experiment.sh run --help
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=lib/load_env.sh
. "$root/scripts/lib/load_env.sh"
pursuit_load_env "$root" experiment.sh
command=${1:-}
case "$command" in
  # One entry point, which catches Ctrl-C and SIGTERM from its first statement on (the
  # commands' imports included): an interrupt is one line and exit status 130.
  run|train|fig2|fig3|table3|all|report)
    exec python3 -m pursuit_bringup.experiments.entry "$@" ;;
  ""|-h|--help) sed -n '2,9p' "$0"; exit 0 ;;
  *) echo "experiment.sh: unknown command '$command' (allowed: run, train, fig2, fig3," \
       "table3, all, report)" >&2; exit 2 ;;
esac
