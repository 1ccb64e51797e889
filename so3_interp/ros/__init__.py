"""
The ROS 2 adapter: the node ``so3_interp`` and the ROS-free rules it follows.

``node`` (parameters, profiles, spinning), ``channel`` (a service, a waypoint input and their
topics: the node's own and one per profile), ``executor`` (quick callbacks inline, large plans
on a pool), ``messages`` and ``stream`` with rclpy and the message packages; ROS-free:
``params`` (the parameter table and its checks), ``profiles`` (profile names), ``schedule``
(frames, stamps and the stream's timing), ``commanded`` (a channel's commanded state, which a
goal takes over from) and ``environment`` (DDS kept on this machine for
tests and benchmarks).  Nothing in the package imports this layer.
"""
