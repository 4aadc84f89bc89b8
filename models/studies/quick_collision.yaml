# The quick study with collision checking on: four directions, 25 x 25 paths each, the size the
# shipped arms are measured at (README "Shipped arms").
name: quick_collision
directions:
  heading_deg: [180, 210]
  pitch_deg: [0, 15]
grid:
  extent_m: 1.2
  step_m: 0.1
d_th_m: 0.25
v_th_mps: 0.15
orientation_mode: full
collision_checking: true
clearance_m: 0.02
