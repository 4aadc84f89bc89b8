# dockplan sim-sweep: the paper's Fig. 8 (mean absolute tracking error over the AUV's lateral
# velocity, identical paths at varying speeds) reproduced on the HITL arm, for two set-ups, from a
# still vehicle to beyond m(P) of the region's centre (0.127 m/s, acceleration-aware).
# Units in the key names.
scenario: ../scenarios/hitl_short.yaml
lateral_velocities_mps: [0.0, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14]
repetitions: 3
drift_centre_s: 6.0     # every speed crosses the centre of the path grid 6 s after the start
setups:
  # As the paper's lab (Section V): the docking pose of the vehicle's current position (no
  # velocity-based prediction), no delay compensation, conservatively tuned joint PID loops, a
  # 10 Hz control rate, the bridge holding each setpoint until the next.
  paper-like:
    preset: conservative
    rate_hz: 10
    zero_order_hold: true
    prediction: position-only
    delay_compensation: false
    prediction_filter_s: 0
  # This project's controller at its defaults (velocity-based prediction to the capture instant,
  # delay compensation, the prediction filter), the tuned loops, 100 Hz.
  dockplan:
    preset: tuned
    rate_hz: 100
    zero_order_hold: false
