# Acceleration limits of the dockplan industrial_6dof arm (industrial_6dof.urdf); velocity limits stay the URDF's.
# MoveIt joint_limits.yaml convention. Units: rad/s, rad/s^2 (m/s, m/s^2 for prismatic joints).
joint_limits:
  a1:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  a2:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  a3:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  a4:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3
  a5:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3
  a6:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 4
