// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/own_requests.hpp"

#include <algorithm>

namespace robstride::dds {

void OwnRequests::merge(std::vector<Waiting>& into, const Waiting& item) {
  const auto same = std::find_if(into.begin(), into.end(), [&item](const Waiting& w) {
    return w.bus == item.bus && w.request.motor == item.request.motor && w.request.op == item.request.op;
  });
  if (same == into.end()) {
    into.push_back(item);
    return;
  }
  Waiting newer = item;
  newer.refused_before = item.refused_before || same->refused_before;
  into.erase(same);  // the newer one goes last: it was asked for after everything still waiting
  into.push_back(newer);
}

void OwnRequests::add(std::size_t bus, const core::AdminRequest& request) {
  const std::lock_guard lock(mutex_);
  merge(waiting_, Waiting{bus, request, false});
}

void OwnRequests::submit_waiting(const Submit& submit, const Refused& refused) {
  std::vector<Waiting> taken;
  {
    const std::lock_guard lock(mutex_);
    taken.swap(waiting_);
  }
  std::vector<Waiting> kept;
  for (Waiting& w : taken) {
    if (submit(w.bus, w.request)) {
      continue;
    }
    if (!w.refused_before) {
      refused(w);
      w.refused_before = true;
    }
    kept.push_back(w);
  }
  const std::lock_guard lock(mutex_);
  for (const Waiting& w : waiting_) {  // added meanwhile: newer than what was kept
    merge(kept, w);
  }
  waiting_ = std::move(kept);
}

std::size_t OwnRequests::waiting() const {
  const std::lock_guard lock(mutex_);
  return waiting_.size();
}

}  // namespace robstride::dds
