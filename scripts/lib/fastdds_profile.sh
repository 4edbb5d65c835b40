#!/usr/bin/env bash
# Sourced by env.sh and scripts/lib/load_env.sh: pursuit_fastdds_profile ROOT points Fast
# DDS at the stack's profile for the discovery range in force, unless the shell names a
# profile of its own. The same rule, for Python, is pursuit_bringup.dds_profiles
# (tests/unit/bringup/test_dds_profiles.py holds both to one table).
#
#   LOCALHOST (the scripts' default)  config/fastdds.xml: writer heartbeats only, since
#                                      rmw_fastrtps sets the transports there itself
#   SUBNET, SYSTEM_DEFAULT, OFF        config/fastdds_subnet.xml: the same writers, and
#                                      ROS_STATIC_PEERS reaching 32 processes a host
#   FASTDDS_BUILTIN_TRANSPORTS set     config/fastdds.xml: the transports you chose stand
#
# "The stack's" is a path ending in pursuit_bringup/config/fastdds.xml or
# .../fastdds_subnet.xml (this checkout, or an install's share/); the one chosen stays in
# the folder of the first variable that names one. Fast DDS 2.14 (Jazzy) reads
# FASTRTPS_DEFAULT_PROFILES_FILE, 3.x FASTDDS_...: both are set to the same file, and a
# file of your own named in only one of them is copied into the other (otherwise Jazzy
# would read no profile at all). Decided at each start, so that a range exported after
# sourcing env.sh still counts.
pursuit_fastdds_profile() {
  local config="" own="" wanted=fastdds_subnet.xml variable current
  if [ "${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}" = LOCALHOST ] \
      || [ -n "${FASTDDS_BUILTIN_TRANSPORTS:-}" ]; then
    wanted=fastdds.xml
  fi
  # Static peers are other hosts; under LOCALHOST the stack's profile leaves Fast DDS's
  # 4 processes a peer host (docs/install.md), so a host's fifth would never be found.
  if [ -n "${ROS_STATIC_PEERS:-}" ] && [ "${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}" = LOCALHOST ] \
      && [ -z "${FASTDDS_BUILTIN_TRANSPORTS:-}" ]; then
    echo "pursuit: ROS_STATIC_PEERS is set but discovery is LOCALHOST (the scripts' default):" \
      "export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET for several hosts (docs/install.md)" >&2
  fi
  for variable in FASTRTPS_DEFAULT_PROFILES_FILE FASTDDS_DEFAULT_PROFILES_FILE; do
    current=${!variable:-}
    case "$current" in
      "") ;;
      */pursuit_bringup/config/fastdds.xml | */pursuit_bringup/config/fastdds_subnet.xml)
        [ -n "$config" ] || config=${current%/*} ;;
      *) [ -n "$own" ] || own=$current ;;
    esac
  done
  if [ -n "$own" ]; then
    for variable in FASTRTPS_DEFAULT_PROFILES_FILE FASTDDS_DEFAULT_PROFILES_FILE; do
      [ -n "${!variable:-}" ] || export "$variable=$own"
    done
    return 0
  fi
  config=${config:-$1/src/pursuit_bringup/config}
  export FASTRTPS_DEFAULT_PROFILES_FILE="$config/$wanted"
  export FASTDDS_DEFAULT_PROFILES_FILE="$config/$wanted"
}
