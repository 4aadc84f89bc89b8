# Predefined preparation trajectory of the dockplan HITL 4-DOF lab arm (hitl_4dof.urdf): the via
# points, in deg, between the home configuration and the nominal docking pose, as the reference
# arm's file (see reference_5dof.preparation.yaml for how they are used). Illustrative.
#
# Home (stowed against the DS): slew 0, shoulder 80, elbow -150, wrist yaw 0 deg.
preparation:
  waypoints_deg:
    - [0.0, 60.0, -110.0, 0.0]
    - [0.0, 35.0, -60.0, 0.0]
