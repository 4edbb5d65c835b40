"""ROS-free core of the pursuit coordinator: team formation by association rules.

Nothing here imports rclpy; the ROS node and the headless runner drive
`coordinator.Coordinator`. See shared/spec/algorithm.md section 3 for what is the paper's and
what is our reading.

The package imports nothing itself: the coordinator node's first import (its signal
handling, ``pursuit_sim.ros_signals``) must not wait for mlxtend and pandas, which
the core's modules import (a Ctrl-C in that second was a traceback).
"""
