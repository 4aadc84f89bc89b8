# The quick study's size in axis mode with collision checking on: four directions, 25 x 25 paths
# each, for the arms with fewer joints than full mode needs (hitl_4dof, ypr_4dof; README
# "Shipped arms"). Units are in the key names (degrees and metres at this edge; SI inside).
name: quick_axis
directions:
  heading_deg: [180, 210]
  pitch_deg: [0, 15]
grid:
  extent_m: 1.2
  step_m: 0.1
d_th_m: 0.25
v_th_mps: 0.15
orientation_mode: axis
collision_checking: true
clearance_m: 0.02
