// SPDX-License-Identifier: Apache-2.0
#include "flap_watch.hpp"

namespace robstrided {

FlapWatch::Summary FlapWatch::summary_of(std::size_t motor, const Window& w, std::uint64_t overruns) noexcept {
  return Summary{motor, w.changes, w.changes - kLoggedPerWindow,
                 overruns >= w.overruns_at_start ? overruns - w.overruns_at_start : 0, kWindowNs};
}

bool FlapWatch::on_change(std::size_t motor, std::int64_t now_ns, std::uint64_t overruns) {
  if (motor >= motors_.size()) {
    return true;
  }
  Window& w = motors_[motor];
  if (w.changes == 0 || now_ns - w.start_ns >= kWindowNs) {
    w = Window{now_ns, overruns, 0};
  }
  ++w.changes;
  return w.changes <= kLoggedPerWindow;
}

std::vector<FlapWatch::Summary> FlapWatch::ended(std::int64_t now_ns, std::uint64_t overruns) {
  std::vector<Summary> out;
  for (std::size_t motor = 0; motor < motors_.size(); ++motor) {
    Window& w = motors_[motor];
    if (w.changes > kLoggedPerWindow && now_ns - w.start_ns >= kWindowNs) {
      out.push_back(summary_of(motor, w, overruns));
      w = Window{};
    }
  }
  return out;
}

}  // namespace robstrided
