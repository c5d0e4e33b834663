// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace robstride::dds {

// The newest command sequence number of each DDS writer, keyed by the writer's
// instance handle — which another participant cannot take, unlike a client id
// string. DDS delivers one writer's samples in order, so a sequence that goes
// back means the writer restarted its count: it is accepted and reported, never
// locked out. Bounded: the writer seen longest ago makes room, and writers no
// longer matched are forgotten.
class WriterSequences {
 public:
  static constexpr std::size_t kDefaultCapacity = 256;

  explicit WriterSequences(std::size_t capacity = kDefaultCapacity);

  struct Seen {
    bool restarted = false;      // lower than this writer's last
    std::uint64_t previous = 0;  // the writer's last sequence, 0 for a new writer
  };
  Seen note(std::uint64_t writer, std::uint64_t sequence, std::int64_t now_ns);
  // Forgets every writer not in `present` (the reader's matched publications).
  void keep_only(std::span<const std::uint64_t> present);
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }

 private:
  struct Entry {
    std::uint64_t writer = 0;
    std::uint64_t sequence = 0;
    std::int64_t seen_ns = 0;
  };
  std::size_t capacity_;
  std::vector<Entry> entries_;
};

}  // namespace robstride::dds
