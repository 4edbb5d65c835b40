#!/usr/bin/env bash
# One robot; give it -p id:=N and its namespace, e.g. -r __ns:=/pursuit/predator_3.
# Usage: scripts/predator.sh [--ros-args ...]   (parameters with -p name:=value or --params-file)
PURSUIT_NODE_SCRIPT="$0" exec "$(dirname "${BASH_SOURCE[0]}")/lib/ros_run.sh" pursuit_predator predator_node "$@"
