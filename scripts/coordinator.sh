#!/usr/bin/env bash
# Team formation (association rules or a baseline).
# Usage: scripts/coordinator.sh [--ros-args ...]   (parameters with -p name:=value or --params-file)
PURSUIT_NODE_SCRIPT="$0" exec "$(dirname "${BASH_SOURCE[0]}")/lib/ros_run.sh" pursuit_coordinator coordinator_node "$@"
