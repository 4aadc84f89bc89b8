# hardware: the device seam (lifecycle with result codes), the loopback mock, the simulated arm,
# gantry and acoustic sensor, and the DDS bridge with its watchdog. Uses solver (models, limits)
# and transport (the bridge's participant and topics); never includes a planner header.
dockplan_module(hardware
  DEPENDS
    dockplan::solver
    dockplan::transport
  PRIVATE_DEPENDS
    yaml-cpp
    Threads::Threads)
