# Simulated joint position loops of the dockplan HITL 4-DOF lab arm (hitl_4dof.urdf), read by
# `dockplan bridge --device sim --config` and `dockplan sim`. Illustrative, like the arm.
#
# Each joint: a = kp·e + ki·∫e dt + kd·(v_ff − v) commands the actuator's acceleration, e the
# encoder's position error, v_ff the setpoint's velocity when velocity_feedforward is on. With
# ki = 0 and no saturation the closed loop is exactly q̈ + kd·q̇ + kp·q = kp·q_ref:
# ωn = √kp, ζ = kd / (2√kp). Gains in 1/s² (kp), 1/s³ (ki), 1/s (kd).
preset: tuned
presets:
  # As the paper's lab describes its joint loops: conservatively tuned. ωn = 3 rad/s, ζ = 1, no
  # velocity feedforward: a ramp is followed with a lag of 2ζ/ωn = 0.67 s.
  conservative:
    kp_per_s2: 9.0
    kd_per_s: 6.0
    ki_per_s3: 0.0
    integral_limit_rad_s: 0.05
    velocity_feedforward: false
  # ωn = 12 rad/s, ζ = 0.9, with velocity feedforward: a ramp is followed without lag.
  tuned:
    kp_per_s2: 144.0
    kd_per_s: 21.6
    ki_per_s3: 0.0
    integral_limit_rad_s: 0.02
    velocity_feedforward: true
actuator:
  step_s: 0.001                 # 1 kHz loop and integration
  transport_delay_s: 0.005      # fieldbus: setpoint to loop
  encoder_resolution_rad: 1.0e-4  # ≈ 16 bit per revolution
  encoder_noise_rad: 5.0e-5
  actuator_limit_scale: 1.5     # the drive saturates at 1.5× the planning limits
  seed: 1
