"""
The ROS 2 adapter: the node ``so3_interp`` and the ROS-free rules it follows.

``node`` (parameters, the ``~/interpolate`` service, topics and the stream, with rclpy),
``params`` (the parameter table and its checks), ``schedule`` (frames, stamps and the stream's
timing) and ``environment`` (DDS kept on this machine for tests and benchmarks).  Only
``node`` imports rclpy, and nothing in the package imports this layer.
"""
