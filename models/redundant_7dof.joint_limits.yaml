# Acceleration limits of the dockplan redundant_7dof arm (redundant_7dof.urdf); velocity limits stay the URDF's.
# MoveIt joint_limits.yaml convention. Units: rad/s, rad/s^2 (m/s, m/s^2 for prismatic joints).
joint_limits:
  s1:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  s2:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  s3:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.5
  e1:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.5
  e2:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3
  w1:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3
  w2:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 4
