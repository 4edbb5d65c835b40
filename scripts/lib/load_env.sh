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
  else
    echo "$me: no env.sh; run scripts/setup.sh (or make run), or source ROS 2 and this workspace's install/setup.bash" >&2
    exit 1
  fi
  pursuit_fastdds_profile "$root"
}

# The stack's Fast DDS profile for the discovery range in force, unless the shell names
# one of its own: config/fastdds.xml under LOCALHOST (writer heartbeats only, since
# rmw_fastrtps sets the transports there itself), config/fastdds_subnet.xml under any
# other range (the same writers, and ROS_STATIC_PEERS reaching 32 processes a host).
# Decided here, at each start, so that a range exported after env.sh still counts.
pursuit_fastdds_profile() {
  local config="$1/src/pursuit_bringup/config" wanted=fastdds_subnet.xml variable
  [ "${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}" = LOCALHOST ] && wanted=fastdds.xml
  for variable in FASTDDS_DEFAULT_PROFILES_FILE FASTRTPS_DEFAULT_PROFILES_FILE; do
    case "${!variable:-}" in
      "" | "$config/fastdds.xml" | "$config/fastdds_subnet.xml")
        export "$variable=$config/$wanted" ;;
    esac
  done
}
