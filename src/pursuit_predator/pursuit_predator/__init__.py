"""One pursuit robot: the ROS-free brain (search, forecast, targets, motion, attributes).

The predator node only turns messages into these objects and back; see ``brain.py``.
"""
