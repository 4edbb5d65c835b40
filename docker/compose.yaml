# One pursuit, one container per node: the world, the coordinator, 4 robots and the
# recorder, all on one ROS_DOMAIN_ID, Fast DDS over UDP only (the image's profile).
#   docker compose -f docker/compose.yaml build
#   RUN_NAME=run1 docker compose -f docker/compose.yaml up
# writes runs/run1/bag (rosbag2, MCAP) and runs/run1/summary.json on the host; every
# container exits by itself when the episode ends. More robots: copy a predator block
# with the next id, and give every n_predators the new count (docs/install.md).
# Several hosts: network_mode host and ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (the default
# here) find each other on one subnet; elsewhere set ROS_STATIC_PEERS. Start on each
# host only its services: docker compose -f docker/compose.yaml up world recorder
x-node: &node
  image: pursuit:jazzy
  build: {context: .., dockerfile: docker/Dockerfile}
  network_mode: host
  # UDP only under SUBNET (the image's profile); under LOCALHOST rmw_fastrtps adds its
  # shared-memory transport back, which then needs the host's /dev/shm.
  ipc: host
  environment:
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-42}"
    ROS_AUTOMATIC_DISCOVERY_RANGE: "${ROS_AUTOMATIC_DISCOVERY_RANGE:-SUBNET}"
    ROS_STATIC_PEERS: "${ROS_STATIC_PEERS:-}"
  volumes: ["${PURSUIT_RUNS:-../runs}:/runs"]

services:
  world:
    <<: *node
    command: >-
      ros2 run pursuit_sim world_node --ros-args -r __ns:=/pursuit
      -p n_predators:=4 -p seed:=${SEED:-0} -p wait_for_recorder:=true
      -p summary_path:=/runs/${RUN_NAME:-compose}/summary.json
  coordinator:
    <<: *node
    command: >-
      ros2 run pursuit_coordinator coordinator_node --ros-args -r __ns:=/pursuit
      -p n_predators:=4 -p seed:=${SEED:-0}
  predator_0:
    <<: *node
    command: >-
      ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_0
      -p id:=0 -p n_predators:=4 -p motion:=joint
  predator_1:
    <<: *node
    command: >-
      ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_1
      -p id:=1 -p n_predators:=4 -p motion:=joint
  predator_2:
    <<: *node
    command: >-
      ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_2
      -p id:=2 -p n_predators:=4 -p motion:=joint
  predator_3:
    <<: *node
    command: >-
      ros2 run pursuit_predator predator_node --ros-args -r __ns:=/pursuit/predator_3
      -p id:=3 -p n_predators:=4 -p motion:=joint
  recorder:
    <<: *node
    command: >-
      ros2 run pursuit_bringup recorder_node --ros-args -r __ns:=/pursuit
      -p output:=/runs/${RUN_NAME:-compose}/bag
