# A small study for the shipped arms' suite tests: one direction, 9 x 9 paths, collision on.
name: small_collision
directions:
  heading_deg: [180]
  pitch_deg: [0]
grid:
  extent_m: 0.4
  step_m: 0.1
d_th_m: 0.25
v_th_mps: 0.1
orientation_mode: full
collision_checking: true
