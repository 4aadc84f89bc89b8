joint_limits:
  ? [j1, j2]
  : {has_acceleration_limits: true, max_acceleration: 2}
