# Joint acceleration limits of the dockplan yaw-pitch-pitch-roll 4-DOF arm (ypr_4dof.urdf), in MoveIt's
# joint_limits.yaml convention. Units: rad/s (velocity), rad/s^2 (acceleration).
#
# Illustrative, like the arm: the lab arm's joints with a faster wrist roll. Velocity
# limits come from the URDF (has_velocity_limits is false here, so <limit velocity> stays in force).
joint_limits:
  slew:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3.0
  shoulder:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3.0
  elbow:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 3.0
  wrist_roll:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 4.0
