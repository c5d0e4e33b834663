// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/reply_gather.hpp"

#include <algorithm>

namespace robstride::core {

void ReplyGather::completed(std::size_t members, std::int64_t round_trip_ns, bool late) noexcept {
  if (members < 2 || members >= learned_.size()) {
    return;
  }
  Learned& l = learned_[members];
  if (late || l.round_trip_ns == 0) {
    l.round_trip_ns = round_trip_ns;
    l.hits = 0;
    return;
  }
  const int shift = std::max(kFirstStepShift - l.hits, kLastStepShift);
  const std::int64_t earlier = std::max<std::int64_t>(l.round_trip_ns >> shift, 1);
  l.round_trip_ns = std::max<std::int64_t>(std::min(l.round_trip_ns, round_trip_ns) - earlier, 1);
  l.hits = std::min(l.hits + 1, kFirstStepShift - kLastStepShift);
}

}  // namespace robstride::core
