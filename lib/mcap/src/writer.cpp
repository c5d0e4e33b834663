// SPDX-License-Identifier: Apache-2.0
#include "robstride/mcap/writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <stdexcept>

namespace robstride::mcap {

namespace {

constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Op : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  statistics = 0x0B,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

// Little-endian fields, as the specification's serialization section has them.
class Fields {
 public:
  template <typename Unsigned>
  Fields& put(Unsigned value) {
    for (std::size_t i = 0; i < sizeof(Unsigned); ++i) {
      bytes_.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFFU));
    }
    return *this;
  }
  Fields& text(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size()));
    return raw(std::as_bytes(std::span(s.data(), s.size())));
  }
  Fields& raw(std::span<const std::byte> data) {
    bytes_.insert(bytes_.end(), data.begin(), data.end());
    return *this;
  }
  Fields& text_map(const std::map<std::string, std::string>& map) {
    Fields entries;
    for (const auto& [key, value] : map) {
      entries.text(key).text(value);
    }
    return prefixed(entries);
  }
  Fields& count_map(const std::map<std::uint16_t, std::uint64_t>& map) {
    Fields entries;
    for (const auto& [key, value] : map) {
      entries.put(key).put(value);
    }
    return prefixed(entries);
  }
  Fields& prefixed(const Fields& inner) {
    put(static_cast<std::uint32_t>(inner.bytes_.size()));
    return raw(inner.bytes_);
  }
  [[nodiscard]] const std::vector<std::byte>& bytes() const noexcept { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

std::vector<std::byte> record(std::uint8_t opcode, const std::vector<std::byte>& content) {
  Fields r;
  r.put(opcode).put(static_cast<std::uint64_t>(content.size())).raw(content);
  return r.bytes();
}

std::uint32_t crc_of(std::uint32_t crc, std::span<const std::byte> bytes) {
  return static_cast<std::uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

Writer::Writer(std::ostream& out, Options options) : out_(out), options_(std::move(options)) {
  emit(std::as_bytes(std::span(kMagic)));
  emit_record(Op::header, Fields().text(options_.profile).text(options_.library).bytes());
}

void Writer::emit(std::span<const std::byte> bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = crc_of(data_crc_, bytes);
  offset_ += bytes.size();
}

void Writer::emit_record(std::uint8_t opcode, const std::vector<std::byte>& content) { emit(record(opcode, content)); }

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (closed_ || schemas_.size() >= 0xFFFF) {
    throw std::logic_error("mcap::Writer::add_schema after close() or beyond 65535 schemas");
  }
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  Fields f;
  f.put(id).text(name).text(encoding).text(data);
  schemas_.push_back(f.bytes());
  emit_record(Op::schema, f.bytes());  // in the data section, before any channel or chunk that needs it
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (closed_ || channels_.size() >= 0xFFFF || schema_id > schemas_.size()) {
    throw std::logic_error("mcap::Writer::add_channel after close(), beyond 65535 channels or of an unknown schema");
  }
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  Fields f;
  f.put(id).put(schema_id).text(topic).text(message_encoding).text_map(metadata);
  channels_.push_back(f.bytes());
  emit_record(Op::channel, f.bytes());
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                   std::span<const std::byte> data) {
  if (closed_ || channel_id == 0 || channel_id > channels_.size()) {
    throw std::logic_error("mcap::Writer::write after close() or on an unknown channel");
  }
  const std::uint64_t sequence = ++channel_counts_[channel_id];
  Fields f;
  f.put(channel_id).put(static_cast<std::uint32_t>(sequence)).put(log_time_ns).put(publish_time_ns).raw(data);
  if (chunk_messages_.empty()) {
    chunk_start_ = chunk_end_ = log_time_ns;
  }
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  chunk_messages_[channel_id].emplace_back(log_time_ns, chunk_.size());
  const auto r = record(Op::message, f.bytes());
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  start_time_ = message_count_ == 0 ? log_time_ns : std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  ++message_count_;
  if (chunk_.size() >= options_.chunk_bytes) {
    end_chunk();
  }
}

void Writer::end_chunk() {
  if (!chunk_.empty()) {
    ChunkIndex index;
    index.start_time = chunk_start_;
    index.end_time = chunk_end_;
    index.offset = offset_;
    index.records_size = chunk_.size();
    Fields f;
    f.put(chunk_start_).put(chunk_end_).put(static_cast<std::uint64_t>(chunk_.size()));
    f.put(crc_of(0, chunk_)).text("").put(static_cast<std::uint64_t>(chunk_.size())).raw(chunk_);
    emit_record(Op::chunk, f.bytes());
    index.length = offset_ - index.offset;
    const std::uint64_t indexes_start = offset_;
    for (const auto& [channel_id, entries] : chunk_messages_) {
      Fields list;
      for (const auto& [time, position] : entries) {
        list.put(time).put(position);
      }
      index.index_offsets[channel_id] = offset_;
      emit_record(Op::message_index, Fields().put(channel_id).prefixed(list).bytes());
    }
    index.index_length = offset_ - indexes_start;
    chunk_indexes_.push_back(index);
    chunk_.clear();
    chunk_messages_.clear();
  }
  out_.flush();
}

void Writer::close() {
  if (closed_) {
    return;
  }
  end_chunk();
  emit_record(Op::data_end, Fields().put(data_crc_).bytes());
  // The summary: each group of one opcode, with its place in the summary offsets.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  const auto emit_summary = [&](std::uint8_t opcode, const std::vector<std::byte>& content) {
    const auto r = record(opcode, content);
    summary_crc = crc_of(summary_crc, r);
    emit(r);
  };
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](std::uint8_t opcode, const auto& emit_all) {
    const std::uint64_t start = offset_;
    emit_all();
    if (offset_ > start) {
      groups.push_back({opcode, {start, offset_ - start}});
    }
  };
  group(Op::schema, [&] {
    for (const auto& s : schemas_) {
      emit_summary(Op::schema, s);
    }
  });
  group(Op::channel, [&] {
    for (const auto& c : channels_) {
      emit_summary(Op::channel, c);
    }
  });
  group(Op::statistics, [&] {
    Fields f;
    f.put(message_count_).put(static_cast<std::uint16_t>(schemas_.size()));
    f.put(static_cast<std::uint32_t>(channels_.size())).put(std::uint32_t{0}).put(std::uint32_t{0});
    f.put(static_cast<std::uint32_t>(chunk_indexes_.size())).put(start_time_).put(end_time_);
    emit_summary(Op::statistics, f.count_map(channel_counts_).bytes());
  });
  group(Op::chunk_index, [&] {
    for (const auto& c : chunk_indexes_) {
      Fields f;
      f.put(c.start_time).put(c.end_time).put(c.offset).put(c.length).count_map(c.index_offsets);
      f.put(c.index_length).text("").put(c.records_size).put(c.records_size);
      emit_summary(Op::chunk_index, f.bytes());
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [opcode, place] : groups) {
    emit_summary(Op::summary_offset, Fields().put(opcode).put(place.first).put(place.second).bytes());
  }
  // The footer's CRC covers the summary, the offsets and the footer up to its own CRC field.
  Fields footer_head;
  footer_head.put(static_cast<std::uint8_t>(Op::footer)).put(std::uint64_t{20});
  footer_head.put(summary_start).put(summary_offset_start);
  summary_crc = crc_of(summary_crc, footer_head.bytes());
  emit(footer_head.bytes());
  emit(Fields().put(summary_crc).bytes());
  emit(std::as_bytes(std::span(kMagic)));
  out_.flush();
  closed_ = true;
}

}  // namespace robstride::mcap
