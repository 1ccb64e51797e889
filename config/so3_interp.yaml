# Parameters of the so3_interp node, in any namespace:
#   ros2 run so3_interp interpolator --ros-args --params-file <this file>
# Each is checked on start and on every change (ros2 param set); a bad value is refused.
/**/so3_interp:
  ros__parameters:
    parameterization: geodesic  # XYZ ... ZYZ (12 sequences), geodesic, rotation_vector,
                                #   quaternion, spline
    combination: best           # SSS ... LLL, best (Euler sequences only)
    transition: best            # 1A1B, 1A2B, 2A1B, 2A2B, best (Euler sequences only)
    samples: 100                # N, both ends included: 2 ... 100000
    duration: 1.0               # seconds from the first to the last sample, > 0 (the least,
                                #   when a rate limit below needs longer)
    timing: linear              # linear, cubic, quintic (minimum jerk), trapezoidal, optimal
                                #   (as fast as the limits allow)
    max_angular_velocity: 0.0   # rad/s, 0: no limit
    max_angular_acceleration: 0.0  # rad/s^2, 0: no limit (not with timing linear)
    max_angular_jerk: 0.0       # rad/s^3, 0: no limit (timing quintic or optimal)
    max_angle_rate: 0.0         # rad/s, each Euler angle (Euler sequences), 0: no limit
    max_angle_acceleration: 0.0  # rad/s^2, each Euler angle, 0: no limit
    norm: '1'                   # 1, 2, inf, fro, angle (a string: quote 1 and 2)
    stream: realtime            # ~/orientation, ~/angular_velocity: realtime, burst, off
    frame_id: map               # used when a request's header has none
    joint_name: orientation     # the one joint of ~/trajectory
    lock_tolerance: 1.0e-06     # rad: Euler boundaries this near gimbal lock count as locked
    initial_orientation: [0.0, 0.0, 0.0, 1.0]  # x, y, z, w: where the first ~/goal starts
                                #   from, at rest, before any plan (normalized when used)
