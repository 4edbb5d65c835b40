#!/usr/bin/env bash
# The world simulator (grid, evaders, capture) on the tick protocol.
# Usage: scripts/world.sh [--ros-args ...]   (parameters with -p name:=value or --params-file)
PURSUIT_NODE_SCRIPT="$0" exec "$(dirname "${BASH_SOURCE[0]}")/lib/ros_run.sh" pursuit_sim world_node "$@"
