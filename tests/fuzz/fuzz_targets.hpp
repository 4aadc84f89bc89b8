#pragma once
// The fuzz targets: one function per input kind, each feeding bytes to that kind's validating
// entry point. Built two ways (tests/fuzz/CMakeLists.txt): with clang and libFuzzer
// (scripts/fuzz.sh), where LLVMFuzzerTestOneInput calls one of them, and into the normal suite,
// where fuzz_corpus_test runs every file of tests/fuzz/corpus/<target>/ through its target.
// A target returns 0 for an input refused with the kind's documented error and for an accepted
// one; anything else (another exception, a sanitizer report, a signal) is a crash.

#include <cstddef>
#include <cstdint>

namespace dockplan::fuzz {

int urdf(const std::uint8_t* data, std::size_t size);          ///< URDF + collision geometry
int joint_limits(const std::uint8_t* data, std::size_t size);  ///< joint_limits.yaml
int srdf(const std::uint8_t* data, std::size_t size);          ///< SRDF disable_collisions
int study(const std::uint8_t* data, std::size_t size);         ///< study YAML
int scenario(const std::uint8_t* data, std::size_t size);      ///< lab scenario YAML
int analysis_json(const std::uint8_t* data, std::size_t size); ///< analysis.json
/// DDS samples: the first byte picks the type, the rest is its CDR payload (encapsulation first).
int dds_samples(const std::uint8_t* data, std::size_t size);

}  // namespace dockplan::fuzz
