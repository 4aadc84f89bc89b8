#include <algorithm>

#include "dockplan/transport/topic.hpp"

namespace dockplan::transport {

void MatchedPeers::update(const eprosima::fastrtps::rtps::InstanceHandle_t& peer, int change) {
  const Guid guid = eprosima::fastrtps::rtps::iHandle2GUID(peer);
  {
    std::lock_guard lock(mutex_);
    const auto it = std::find(peers_.begin(), peers_.end(), guid);
    if (change > 0 && it == peers_.end()) peers_.push_back(guid);
    if (change < 0 && it != peers_.end()) peers_.erase(it);
  }
  changed_.notify_all();
}

std::size_t MatchedPeers::count() const {
  std::lock_guard lock(mutex_);
  return peers_.size();
}

bool MatchedPeers::contains(const Guid& peer) const {
  std::lock_guard lock(mutex_);
  return std::find(peers_.begin(), peers_.end(), peer) != peers_.end();
}

Guid MatchedPeers::of_participant(const eprosima::fastrtps::rtps::GuidPrefix_t& participant) const {
  std::lock_guard lock(mutex_);
  const auto it = std::find_if(peers_.begin(), peers_.end(),
                               [&](const Guid& g) { return g.guidPrefix == participant; });
  return it != peers_.end() ? *it : Guid::unknown();
}

bool MatchedPeers::wait_for_count(std::size_t count,
                                  std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] { return peers_.size() >= count; });
}

bool MatchedPeers::wait_for_peer(const Guid& peer,
                                 std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] {
    return std::find(peers_.begin(), peers_.end(), peer) != peers_.end();
  });
}

}  // namespace dockplan::transport
