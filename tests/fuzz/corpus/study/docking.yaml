# dockplan docking study: the directions `dockplan serve` docks on in the README's walk-through and
# the docking tests, on the reference arm. Acceleration-aware: the metric holds on an arm with
# finite joint accelerations (2 rad/s² here), which the controller's lateral-speed check needs.
# v_th is below the quick study's 0.15 m/s because with real accelerations the largest m of
# 180°/0° is about 0.15 m/s (docs/design.md "Dockability metric").
name: docking
directions:
  heading_deg: [180, 210]
  pitch_deg: [0]
grid:
  extent_m: 1.2
  step_m: 0.1
d_th_m: 0.25
v_th_mps: 0.08
orientation_mode: full
collision_checking: false
clearance_m: 0.02
vehicle_roll_deg: 0
branch_policy: best
acceleration_aware: true
reference_link: base_link
