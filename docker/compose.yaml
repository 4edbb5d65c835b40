# One pursuit, one container per node, on one host or several (docker compose up).
# Every container shares ROS_DOMAIN_ID; with network_mode host, DDS discovery works
# across hosts on one subnet (run the services of each host there).
x-node: &node
  image: pursuit:jazzy
  build: {context: .., dockerfile: docker/Dockerfile}
  network_mode: host
  ipc: host
  environment:
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-42}"
    ROS_AUTOMATIC_DISCOVERY_RANGE: "${ROS_AUTOMATIC_DISCOVERY_RANGE:-SUBNET}"

services:
  world:
    <<: *node
    command: ros2 run pursuit_sim world_node --ros-args -r __ns:=/pursuit -p n_predators:=4 -p seed:=0
  coordinator:
    <<: *node
    command: ros2 run pursuit_coordinator coordinator_node --ros-args -r __ns:=/pursuit -p seed:=0 -p n_predators:=4
  predator_0:
    <<: *node
    command: ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_0 -p id:=0 -p n_predators:=4
  predator_1:
    <<: *node
    command: ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_1 -p id:=1 -p n_predators:=4
  predator_2:
    <<: *node
    command: ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_2 -p id:=2 -p n_predators:=4
  predator_3:
    <<: *node
    command: ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_3 -p id:=3 -p n_predators:=4
  recorder:
    <<: *node
    volumes: ["../runs:/runs"]
    command: ros2 run pursuit_bringup recorder_node --ros-args -r __ns:=/pursuit -p output:=/runs/docker-bag
