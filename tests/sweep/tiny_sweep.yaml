# The sweep tests' sweep: 2 x 2 candidates of the reference arm on a tiny study.
name: tiny
model: ../../models/reference_5dof.urdf
study: tiny_study.yaml
parameters:
  - mount: x
    values_m: [0.15, 0.3]
  - joint: shoulder
    limit: velocity
    values_deg_s: [30, 45]
