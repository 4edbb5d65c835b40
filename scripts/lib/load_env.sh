#!/usr/bin/env bash
# Sourced by the scripts: the stack's environment. With env.sh (scripts/setup.sh, ROS 2
# from wheels) that file; on a real ROS 2 install, the shell the user sourced
# (/opt/ros/jazzy/setup.bash and install/setup.bash). Otherwise one line saying what to do.
# Either way discovery defaults to LOCALHOST (rcl's own default is SUBNET) and Fast DDS
# takes the stack's profile for the range in force (scripts/lib/fastdds_profile.sh).
# shellcheck source=fastdds_profile.sh
. "$(dirname "${BASH_SOURCE[0]}")/fastdds_profile.sh"

pursuit_load_env() {
  local root=$1 me=$2
  if [ -f "$root/env.sh" ]; then
    # shellcheck disable=SC1091
    . "$root/env.sh"
  elif [ -n "${ROS_DISTRO:-}" ] && python3 -c 'import pursuit_sim' 2>/dev/null; then
    export PURSUIT_ROOT="$root"
  else
    echo "$me: no env.sh; run scripts/setup.sh (or make run), or source ROS 2 and this workspace's install/setup.bash" >&2
    exit 1
  fi
  export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
  pursuit_fastdds_profile "$root"
}
