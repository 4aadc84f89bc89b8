# Joint acceleration limits of the dockplan HITL 4-DOF lab arm (hitl_4dof.urdf), in MoveIt's
# joint_limits.yaml convention. Units: rad/s (velocity), rad/s^2 (acceleration).
#
# Illustrative, like the arm: a lab arm lighter than the reference arm, so faster joints. Velocity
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
  wrist_yaw:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 4.0
