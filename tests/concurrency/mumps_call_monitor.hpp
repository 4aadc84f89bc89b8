#pragma once
// Watches every call Ipopt makes into MUMPS in this test binary (mumps_call_monitor.cpp defines
// dmumps_c, which libipopt then calls instead of libdmumps_seq's, and forwards to the real one).

namespace dockplan::testing {

struct MumpsCalls {
  long calls = 0;      ///< dmumps_c calls so far
  long teardowns = 0;  ///< of them, job -2 (an instance destroyed)
  long overlaps = 0;   ///< calls that began while another thread's call was running
};

/// Totals since the process started.
MumpsCalls mumps_calls();

}  // namespace dockplan::testing
