#include "dockplan/transport/topic.hpp"

namespace dockplan::transport {

void WriterLiveliness::update(const eprosima::fastdds::dds::LivelinessChangedStatus& status) {
  {
    std::lock_guard lock(mutex_);
    counts_.alive = status.alive_count;
    counts_.not_alive = status.not_alive_count;
    if (status.alive_count_change > 0) counts_.became_alive += static_cast<std::uint64_t>(status.alive_count_change);
    if (status.not_alive_count_change > 0) counts_.lost += static_cast<std::uint64_t>(status.not_alive_count_change);
  }
  changed_.notify_all();
}

WriterLiveliness::Counts WriterLiveliness::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

bool WriterLiveliness::wait_until(const std::function<bool(const Counts&)>& predicate,
                                  std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] { return predicate(counts_); });
}

}  // namespace dockplan::transport
