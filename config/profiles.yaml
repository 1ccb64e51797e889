# Three profiles beside the node's own ~/interpolate, each with its own service and topics:
#   ros2 run so3_interp interpolator --ros-args --params-file <this file>
#   ros2 service call /so3_interp/zyz_best/interpolate nav_msgs/srv/GetPlan "{...}"
# A profile's parameters are the node's, under <profile>.; those not set here follow the
# node's own (and its later changes), those set here are the profile's until changed with
#   ros2 param set /so3_interp zyz_best.samples 50
# `profiles` is read once, at start: at most 32 names, each a letter then letters, digits and
# single underscores.
/**/so3_interp:
  ros__parameters:
    profiles: [geodesic_quintic, zyz_best, zyx_sss]
    stream: 'off'              # the node's own, followed by every profile here
    geodesic_quintic:          # the shortest rotation, minimum-jerk timing, 2 s
      parameterization: geodesic
      timing: quintic
      duration: 2.0
    zyz_best:                  # ZYZ Euler angles, the best of the 32 candidates
      parameterization: ZYZ
      combination: best
      transition: best
    zyx_sss:                   # roll-pitch-yaw (ZYX), every angle the short way, sets 1A to 1B
      parameterization: ZYX
      combination: SSS
      transition: 1A1B
      samples: 50
