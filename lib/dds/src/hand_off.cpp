// SPDX-License-Identifier: Apache-2.0
#include "hand_off.hpp"

#include <utility>

namespace robstride::dds {

void NoteChannel::flush() {
  bool moved = false;
  while (!overflow_.empty() && queue_.try_push(std::move(overflow_.front()))) {
    overflow_.pop_front();
    moved = true;
  }
  if (moved) {
    ready_.raise();
  }
}

void NoteChannel::send(IntakeNote note) {
  flush();
  if (overflow_.empty() && queue_.try_push(std::move(note))) {
    ready_.raise();
    return;
  }
  // In order behind what already waits. try_push takes the note only when it returns true.
  overflow_.push_back(std::move(note));  // NOLINT(bugprone-use-after-move)
  if (overflow_.size() > kOverflowLimit) {
    overflow_.pop_front();
    ++dropped_;
  }
}

}  // namespace robstride::dds
