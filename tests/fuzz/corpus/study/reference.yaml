# dockplan reference study: 35 approach directions on a fine grid with collision checking
# (385,875 approach paths). Units are in the key names (degrees and metres at this edge).
name: reference
directions:
  heading_deg: {from: 135, to: 225, step: 15}   # 7 headings
  pitch_deg: {from: -30, to: 30, step: 15}      # 5 pitches
grid:
  extent_m: 1.3     # offsets -1.3 ... +1.3 m
  step_m: 0.025     # 105 x 105 paths per direction
d_th_m: 0.10
v_th_mps: 0.20
orientation_mode: full
collision_checking: true
clearance_m: 0.02
vehicle_roll_deg: 0
branch_policy: best
acceleration_aware: false
reference_link: base_link
