# A tiny design study for the sweep tests: one direction, 13 x 13 paths, from the DS axis.
name: tiny
directions:
  heading_deg: [180]
  pitch_deg: [0]
grid:
  extent_m: 0.6
  step_m: 0.1
d_th_m: 0.25
v_th_mps: 0.15
orientation_mode: full
collision_checking: true
reference_link: ds_body
