# Joint acceleration limits of the dockplan reference 5-DOF arm (reference_5dof.urdf), in MoveIt's
# joint_limits.yaml convention. Units: rad/s (velocity), rad/s^2 (acceleration).
#
# A plausible design for a docking station manipulator, not a real product: these limits are
# illustrative. Velocity limits come from the URDF (has_velocity_limits is false here, so the URDF's
# <limit velocity> stays in force).
joint_limits:
  slew:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.0
  shoulder:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.0
  elbow:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.0
  wrist_yaw:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.0
  wrist_roll:
    has_velocity_limits: false
    has_acceleration_limits: true
    max_acceleration: 2.0
