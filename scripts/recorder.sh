#!/usr/bin/env bash
# The rosbag2 recorder; give it -p output:=DIR.
# Usage: scripts/recorder.sh [--ros-args ...]   (parameters with -p name:=value or --params-file)
PURSUIT_NODE_SCRIPT="$0" exec "$(dirname "${BASH_SOURCE[0]}")/lib/ros_run.sh" pursuit_bringup recorder_node "$@"
