// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/writer_sequences.hpp"

#include <algorithm>

namespace robstride::dds {

WriterSequences::WriterSequences(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {
  entries_.reserve(capacity_);
}

WriterSequences::Seen WriterSequences::note(std::uint64_t writer, std::uint64_t sequence, std::int64_t now_ns) {
  const auto it =
      std::find_if(entries_.begin(), entries_.end(), [writer](const Entry& e) { return e.writer == writer; });
  if (it != entries_.end()) {
    const Seen seen{sequence < it->sequence, it->sequence};
    it->sequence = sequence;
    it->seen_ns = now_ns;
    return seen;
  }
  if (entries_.size() >= capacity_) {
    const auto oldest = std::min_element(entries_.begin(), entries_.end(),
                                         [](const Entry& a, const Entry& b) { return a.seen_ns < b.seen_ns; });
    *oldest = Entry{writer, sequence, now_ns};
  } else {
    entries_.push_back(Entry{writer, sequence, now_ns});
  }
  return Seen{};
}

void WriterSequences::keep_only(std::span<const std::uint64_t> present) {
  std::erase_if(entries_, [present](const Entry& e) {
    return std::find(present.begin(), present.end(), e.writer) == present.end();
  });
}

}  // namespace robstride::dds
