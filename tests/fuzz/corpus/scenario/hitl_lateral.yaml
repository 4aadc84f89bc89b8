# dockplan lab scenario: the paper's basin test (Section V) with the HITL 4-DOF arm. The gantry
# drives the AUV mock-up at a fixed heading straight at the arm (heading 180°) while a "linear
# current" drifts it sideways; a USBL on the DS reports its position once a second.
# Units are in the key names (degrees and metres at this edge; SI inside).
name: hitl_lateral
model: ../hitl_4dof.urdf
study: ../studies/hitl.yaml
duration_s: 40
seed: 1
arm_start_deg: [0, 60, -110, 0]  # the first via point of hitl_4dof.preparation.yaml
path:
  heading_deg: 180
  pitch_deg: 0
  approach_speed_mps: 0.1      # along the path
  lateral_velocity_mps: 0.02   # drift along h (to the vehicle's left)
  start_offset_m: [-0.15, 0.0] # (u, v) at t = 0
  start_distance_m: 2.0        # before the DS reference point at t = 0
  sway_amplitude_m: 0.0
  sway_period_s: 10
gantry:
  lower_m: [-1.0, -2.0, -1.0]
  upper_m: [4.0, 2.0, 1.0]
  max_velocity_mps: 0.6
  max_acceleration_mps2: 1.0
sensor:
  mode: usbl
  rate_hz: 1
  range_noise_m: 0.05
  bearing_noise_deg: 0.2
  latency_s: 0.1
  dropout_probability: 0.05
  outlier_probability: 0.02
  outlier_offset_m: 0.5
