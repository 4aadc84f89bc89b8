# dockplan design sweep: the designer's example. 16 Latin-hypercube samples of the reference arm's
# mount offset from the DS axis and its upper-arm length, on the design study (0.05 m grid).
# Run: dockplan sweep models/sweeps/mount_upper_arm.yaml --out sweep-design
#   or: mpirun -n 2 dockplan sweep models/sweeps/mount_upper_arm.yaml --mpi --out sweep-design
name: mount_upper_arm
model: ../reference_5dof.urdf
study: ../studies/design.yaml
objective: inscribed
cost: link_length_m
sampling: {method: latin_hypercube, count: 16, seed: 7}
parameters:
  - mount: x
    bounds_m: [0.15, 0.40]
  - joint: elbow
    origin: x
    bounds_m: [0.35, 0.55]
