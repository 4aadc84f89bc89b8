# dockplan design-sweep study: the quick study's directions on a 0.05 m grid, measured from the DS
# axis (reference_link ds_body) so that moving the arm's mount moves it relative to the paths, and
# with collision checking, so that a mount too close to the DS body costs poses.
name: design
directions:
  heading_deg: [180, 210]
  pitch_deg: [0, 15]
grid:
  extent_m: 1.2     # offsets -1.2 ... +1.2 m from the DS axis
  step_m: 0.05      # 49 x 49 paths per direction
d_th_m: 0.25
v_th_mps: 0.15
orientation_mode: full
collision_checking: true
clearance_m: 0.02
vehicle_roll_deg: 0
branch_policy: best
acceleration_aware: false
reference_link: ds_body
