// MUMPS (sequential) keeps process-global Fortran state, so any two of its calls must be ordered:
// this wrapper counts calls that overlap in time, and writes a plain (non-atomic) counter on
// every call. Correct code orders every call by the solver's Ipopt lock, so that counter is
// race-free; two calls that the lock does not order are a data race on it, which ThreadSanitizer
// reports even when the calls did not happen to overlap in time.
//
// The executable's dmumps_c takes precedence over libdmumps_seq's for libipopt's calls (ELF
// symbol interposition: the linker exports it because a linked shared library references it).

#include "mumps_call_monitor.hpp"

#include <atomic>
#include <cstdlib>
#include <cstdio>

#include <dlfcn.h>
#include <dmumps_c.h>

namespace {

std::atomic<int> g_inside{0};
std::atomic<long> g_calls{0};
std::atomic<long> g_teardowns{0};
std::atomic<long> g_overlaps{0};
long g_unordered = 0;  // plain on purpose, see above

using DmumpsC = void (*)(DMUMPS_STRUC_C*);

DmumpsC real_dmumps_c() {
  static const DmumpsC real = [] {
    auto f = reinterpret_cast<DmumpsC>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (f == nullptr) {
      std::fprintf(stderr, "mumps_call_monitor: dlsym(RTLD_NEXT, dmumps_c) failed: %s\n", dlerror());
      std::abort();
    }
    return f;
  }();
  return real;
}

}  // namespace

extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  const DmumpsC real = real_dmumps_c();
  if (g_inside.fetch_add(1) != 0) g_overlaps.fetch_add(1);
  g_unordered = g_unordered + 1;
  if (id->job == -2) g_teardowns.fetch_add(1);
  real(id);
  g_calls.fetch_add(1);
  g_inside.fetch_sub(1);
}

namespace dockplan::testing {

MumpsCalls mumps_calls() {
  return {g_calls.load(), g_teardowns.load(), g_overlaps.load()};
}

}  // namespace dockplan::testing
