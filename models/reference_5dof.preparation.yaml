# Predefined preparation trajectory of the dockplan reference 5-DOF arm (reference_5dof.urdf):
# the via points, in deg, between the home configuration and the nominal docking pose. dockplan's
# preparation motion falls back to it (each leg the analytic synchronized profile, rest to rest,
# checked densely for clearance) when Ipopt finds no clear time-optimal motion, as the paper does
# for heavily restricted home poses. Illustrative, like the arm itself.
#
# Home (stowed against the DS): slew 0, shoulder 80, elbow -150, wrist yaw 0, wrist roll 0 deg.
preparation:
  waypoints_deg:
    - [0.0, 60.0, -110.0, 0.0, 0.0]
    - [0.0, 35.0, -60.0, 0.0, 0.0]
