# A small pursuit started by hand, node by node (README, "The ROS graph"): 2 robots on a
# 12 x 10 map, 1 evader, 40 ticks, seed 4. Every node reads this file:
#   scripts/world.sh --ros-args -r __ns:=/pursuit --params-file src/pursuit_bringup/config/pursuit_params.yaml
# (the same --params-file for coordinator.sh, and predator.sh with -r
# __ns:=/pursuit/predator_<i> -p id:=<i>). The run's settings are the world's: the
# coordinator and the robots take seed, n_predators, topology, radius, sight rule and
# capture weights from it (a value given to them that differs is refused).
# Parameters: docs/parameters.md.
/pursuit/world:
  ros__parameters:
    n_predators: 2
    seed: 4
    width: 12
    height: 10
    n_evaders: 1
    max_ticks: 40
    summary_path: /tmp/pursuit_by_hand/summary.json
/pursuit/coordinator:
  ros__parameters:
    strategy: association
/**/predator:
  ros__parameters:
    motion: joint          # run_pursuit.sh's; the node's own default is greedy
