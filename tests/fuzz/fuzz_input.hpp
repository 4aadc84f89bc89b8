#pragma once
// What every fuzz target shares: inputs written to a private temporary folder (for the parsers
// that read files), and the rule that only the documented error type may escape a parser.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

namespace dockplan::fuzz {

/// A folder of this process's own under the temporary directory, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("dockplan-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

/// Writes the input bytes to scratch_dir()/name and returns that path.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs parse(); an Expected exception is the parser's clear answer to a bad input, anything
/// else escaping is a crash (abort, which libFuzzer and the corpus test both report).
template <typename Expected, typename Parse>
int expect_only(const char* target, Parse&& parse) {
  try {
    parse();
  } catch (const Expected&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz %s: unexpected %s: %s\n", target, typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}

}  // namespace dockplan::fuzz
