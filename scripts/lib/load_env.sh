#!/usr/bin/env bash
# Sourced by the scripts: the stack's environment. With env.sh (scripts/setup.sh, ROS 2
# from wheels) that file; on a real ROS 2 install, the shell the user sourced
# (/opt/ros/jazzy/setup.bash and install/setup.bash). Otherwise one line saying what to do.
pursuit_load_env() {
  local root=$1 me=$2
  if [ -f "$root/env.sh" ]; then
    # shellcheck disable=SC1091
    . "$root/env.sh"
  elif [ -n "${ROS_DISTRO:-}" ] && python3 -c 'import pursuit_sim' 2>/dev/null; then
    export PURSUIT_ROOT="$root"
    # The stack's Fast DDS writer profile, as env.sh sets it (a 100 ms heartbeat, so a
    # sample a reader discovers late arrives before the protocol's timeouts; the file
    # says why), unless the shell already names one.
    local profile="$root/src/pursuit_bringup/config/fastdds.xml"
    export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$profile}"
    export FASTDDS_DEFAULT_PROFILES_FILE="${FASTDDS_DEFAULT_PROFILES_FILE:-$profile}"
  else
    echo "$me: no env.sh; run scripts/setup.sh (or make run), or source ROS 2 and this workspace's install/setup.bash" >&2
    exit 1
  fi
}
