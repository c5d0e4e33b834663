// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>
#include <vector>

#include "robstride/core/admin.hpp"

namespace robstride::dds {

// The daemon's own requests to its buses (a reload's set_limits), kept until a bus takes them: the
// daemon records a reload as applied once it hands it here, so none may be dropped. A newer request
// of the same operation for the same motor replaces the one still waiting, so what waits is bounded
// by the number of motors. add() from any thread; submit_waiting() from the one thread that holds
// the buses' inboxes.
class OwnRequests {
 public:
  struct Waiting {
    std::size_t bus = 0;
    core::AdminRequest request;
    bool refused_before = false;  // a bus already refused it once (its queue was full)
  };
  // Offers `request` to bus `bus`; false: the bus's queue is full.
  using Submit = std::function<bool(std::size_t bus, const core::AdminRequest& request)>;
  // Called once for each request a bus refused for the first time.
  using Refused = std::function<void(const Waiting& waiting)>;

  void add(std::size_t bus, const core::AdminRequest& request);
  // Offers every waiting request, oldest first; those refused wait for the next call.
  void submit_waiting(const Submit& submit, const Refused& refused);
  [[nodiscard]] std::size_t waiting() const;

 private:
  static void merge(std::vector<Waiting>& into, const Waiting& item);

  mutable std::mutex mutex_;
  std::vector<Waiting> waiting_;
};

}  // namespace robstride::dds
