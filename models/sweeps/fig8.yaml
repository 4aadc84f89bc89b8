# dockplan sim-sweep: the paper's Fig. 8 (mean absolute tracking error over the AUV's lateral
# velocity, identical paths at varying speeds) reproduced on the HITL arm, for two set-ups.
# Units in the key names.
scenario: ../scenarios/hitl_short.yaml
lateral_velocities_mps: [0.0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14]
repetitions: 2
drift_centre_s: 6.0     # every speed crosses the centre of the path grid 6 s after the start
setups:
  # As the paper's lab: conservatively tuned joint PID loops, a 10 Hz control rate, and the bridge
  # holding each setpoint until the next (no delay compensation between setpoints).
  paper-like:
    preset: conservative
    rate_hz: 10
    zero_order_hold: true
  # This project's controller at its defaults, the tuned loops, 100 Hz.
  dockplan:
    preset: tuned
    rate_hz: 100
    zero_order_hold: false
