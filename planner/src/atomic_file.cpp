#include "atomic_file.hpp"

#include <atomic>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace dockplan::planner::internal {
namespace {

// Unique per process and call: concurrent writers (threads, processes) never share a temporary.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  // Appended piece by piece: GCC 12's -Wrestrict misfires on a chain of operator+ here.
  std::string name = ".";
  name.append(path.filename().string());
  name.append(".tmp-");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(++counter));
  return path.parent_path() / name;
}

void commit(const std::filesystem::path& temporary, const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error(path.string() + ": cannot write (rename failed)");
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path temporary = temporary_beside(path);
  {
    std::ofstream out(temporary, std::ios::binary);
    if (out) write(out);
    out.flush();
    if (!out) {
      std::error_code error;
      std::filesystem::remove(temporary, error);
      throw std::runtime_error(path.string() + ": cannot write");
    }
  }
  commit(temporary, path);
}

void copy_file_atomically(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw std::runtime_error(from.string() + ": cannot read");
  // Inserting an empty stream buffer sets failbit: an empty file copies as nothing written.
  write_file_atomically(to, [&in](std::ostream& out) {
    if (in.peek() != std::ifstream::traits_type::eof()) out << in.rdbuf();
  });
}

bool is_plain_file_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (const char c : name) {
    if (c == '/' || c == '\\' || c == '\0') return false;
  }
  return true;
}

}  // namespace dockplan::planner::internal
