# dockplan lab scenario, short (CI and first runs): the HITL 4-DOF arm, the mock-up driven straight
# at the arm (heading 180°) with a slow sideways drift, its state from a DVL-aided INS at 10 Hz.
# About 8 simulated seconds from START to DOCKED. Units are in the key names.
name: hitl_short
model: ../hitl_4dof.urdf
study: ../studies/hitl.yaml
duration_s: 15
seed: 1
arm_start_deg: [0, 60, -110, 0]  # the first via point of hitl_4dof.preparation.yaml
path:
  heading_deg: 180
  pitch_deg: 0
  approach_speed_mps: 0.1
  lateral_velocity_mps: 0.02
  start_offset_m: [-0.1, 0.0]
  start_distance_m: 1.8
gantry:
  lower_m: [-1.0, -2.0, -1.0]
  upper_m: [4.0, 2.0, 1.0]
  max_velocity_mps: 0.6
  max_acceleration_mps2: 1.0
sensor:
  mode: dvl-ins
  rate_hz: 10
  range_noise_m: 0.01
  bearing_noise_deg: 0.2
  latency_s: 0.05
  dropout_probability: 0.02
  outlier_probability: 0.0
  velocity_noise_mps: 0.01
