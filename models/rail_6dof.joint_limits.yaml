# Acceleration limits of the dockplan rail_6dof arm (rail_6dof.urdf); velocity limits stay the URDF's.
# MoveIt joint_limits.yaml convention. Units: rad/s, rad/s^2 (m/s, m/s^2 for prismatic joints).
joint_limits:
  rail:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 0.5
  yaw:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  shoulder:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  elbow:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2
  wrist_pitch:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3
  wrist_roll:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 4
