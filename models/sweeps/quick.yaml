# dockplan design sweep, small: where to mount the reference arm on the DS and how long its upper
# arm should be, 3 x 2 candidates on a small study (under a minute on 2 cores).
# Run: dockplan sweep models/sweeps/quick.yaml --out sweep-quick
# (models/sweeps/fig8.yaml is another kind of file: a simulator sweep for `dockplan sim-sweep`.)
name: quick
model: ../reference_5dof.urdf      # relative paths are from this file
study: ../studies/design_quick.yaml
objective: inscribed               # rank by the inscribed-circle guaranteed offset (or: mec)
cost: link_length_m                # the Pareto front's cost: total link length (or: joint_speed_sum)
parameters:
  - mount: x                       # the mount joint's origin x: arm base distance from the DS axis
    values_m: [0.15, 0.25, 0.35]
  - joint: elbow                   # the elbow's origin x in the upper arm: the upper arm's length
    origin: x
    values_m: [0.40, 0.50]
