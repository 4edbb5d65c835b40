#!/usr/bin/env bash
# Source ROS 2 and the workspace, then run the command (e.g. ros2 run pursuit_sim world_node).
set -e
# shellcheck disable=SC1091
source /opt/ros/jazzy/setup.bash
# shellcheck disable=SC1091
source /ws/install/setup.bash
exec "$@"
