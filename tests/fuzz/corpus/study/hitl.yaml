# dockplan HITL study: the lab arm (hitl_4dof.urdf) and the one direction the gantry drives the
# mock-up along (heading 180°: straight at the arm, pitch 0). Axis mode: a 4-DOF arm cannot
# constrain the roll as well, and with the heading fixed by the gantry it need not.
# Units are in the key names (degrees and metres at this edge; SI inside).
name: hitl
directions:
  heading_deg: [180]
  pitch_deg: [0]
grid:
  extent_m: 0.6     # offsets -0.6 ... +0.6 m on the projection plane
  step_m: 0.05      # 25 x 25 paths
d_th_m: 0.15        # safety distance: neighbours closer than this must be reachable in time
v_th_mps: 0.10      # guaranteed region: m(P) >= v_th
orientation_mode: axis
collision_checking: true
clearance_m: 0.02
vehicle_roll_deg: 0
branch_policy: best
acceleration_aware: true
reference_link: base_link
