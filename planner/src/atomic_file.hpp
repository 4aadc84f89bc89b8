#pragma once
// Files written whole or not at all: a reader (another run, the cache, a user's script) never sees
// a half-written analysis.json, and a crash leaves the previous file in place.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace dockplan::planner::internal {

/// Writes through a temporary file beside path, then renames it over path. Throws
/// std::runtime_error naming path when it cannot write (the temporary file is removed).
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Copies from to to the same way.
void copy_file_atomically(const std::filesystem::path& from, const std::filesystem::path& to);

/// True when name is a plain file name: not empty, not "." or "..", no directory separator and no
/// NUL, so that folder / name stays inside folder.
bool is_plain_file_name(const std::string& name);

}  // namespace dockplan::planner::internal
