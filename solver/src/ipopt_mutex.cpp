#include "ipopt_mutex.hpp"

namespace dockplan::solver::internal {

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace dockplan::solver::internal
