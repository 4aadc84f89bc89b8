# dockplan quick study: four approach directions on a coarse grid, for a first look (< 1 s).
# Units are in the key names (degrees and metres at this edge; SI inside).
name: quick
directions:
  heading_deg: [180, 210]
  pitch_deg: [0, 15]
grid:
  extent_m: 1.2     # offsets -1.2 ... +1.2 m on the projection plane
  step_m: 0.1       # 25 x 25 paths per direction
d_th_m: 0.25        # safety distance: neighbours closer than this must be reachable in time
v_th_mps: 0.15      # guaranteed region: m(P) >= v_th
orientation_mode: full
collision_checking: false
clearance_m: 0.02
vehicle_roll_deg: 0
branch_policy: best
acceleration_aware: false
reference_link: base_link
