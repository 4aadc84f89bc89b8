# The device seam, the loopback mock and the simulated devices (no DDS).
dockplan_test(device_test
  SOURCES device_lifecycle_test.cpp simulated_arm_test.cpp
  DEPENDS dockplan::hardware
  LABELS hardware)
