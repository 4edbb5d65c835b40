# The pursuit stack on the official ROS 2 Jazzy image: one image, one container per node
# (see compose.yaml). Build from the repository root:
#   docker build -f docker/Dockerfile -t pursuit:jazzy .
FROM ros:jazzy-ros-base

SHELL ["/bin/bash", "-o", "pipefail", "-c"]
# numpy, scipy, pandas, matplotlib and yaml from Ubuntu; mlxtend and rosbags are not
# packaged by Ubuntu or ROS, so they come from PyPI at the versions of requirements/lock.txt.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      python3-numpy python3-scipy python3-pandas python3-matplotlib python3-yaml python3-pip \
 && rm -rf /var/lib/apt/lists/*
COPY requirements/lock.txt /tmp/lock.txt
RUN pip3 install --no-cache-dir --break-system-packages \
      "$(grep -E '^mlxtend==' /tmp/lock.txt)" "$(grep -E '^rosbags==' /tmp/lock.txt)"

WORKDIR /ws
COPY src ./src
COPY scripts ./scripts
RUN source /opt/ros/jazzy/setup.bash \
 && colcon build --event-handlers console_direct- \
 && rm -rf build log

COPY docker/entrypoint.sh /entrypoint.sh
ENTRYPOINT ["/entrypoint.sh"]
CMD ["bash"]
