// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace robstride::mcap {

// Writes one MCAP file (mcap.dev/spec) to a stream: messages in uncompressed chunks, each followed
// by its message indexes; at close() the data end (with the data section's CRC), a summary of
// schemas, channels, statistics and chunk indexes, summary offsets and the footer (with the
// summary's CRC). A file cut off before close() (power lost, SIGKILL) keeps every chunk written
// so far, readable from the start.
class Writer {
 public:
  struct Options {
    std::string profile;                             // "ros2": channels in CDR with ros2msg schemas
    std::string library;                             // who wrote it, for whoever debugs a file
    std::size_t chunk_bytes = std::size_t{1} << 20;  // a chunk ends once its records reach this
  };

  Writer(std::ostream& out, Options options);
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&&) = delete;
  Writer& operator=(Writer&&) = delete;
  ~Writer() = default;

  // Ids count from 1, in the order added.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata);
  // Times in nanoseconds since the Unix epoch; each channel numbers its messages from 1.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::byte> data);
  // Ends the chunk being filled, if it holds anything, and flushes the stream.
  void end_chunk();
  // Ends the file. Nothing may be written after it.
  void close();

  // Bytes on the stream so far, and those a write would add now (its chunk not yet ended).
  [[nodiscard]] std::uint64_t bytes_written() const noexcept { return offset_; }
  [[nodiscard]] std::uint64_t bytes_pending() const noexcept { return chunk_.size(); }
  [[nodiscard]] std::uint64_t messages() const noexcept { return message_count_; }
  [[nodiscard]] std::size_t chunks() const noexcept { return chunk_indexes_.size(); }
  [[nodiscard]] bool good() const { return out_.good(); }

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0, records_size = 0, index_length = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };

  void emit(std::span<const std::byte> bytes);
  void emit_record(std::uint8_t opcode, const std::vector<std::byte>& content);

  std::ostream& out_;
  Options options_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;                              // of every byte so far: the data section's CRC at close()
  std::vector<std::vector<std::byte>> schemas_, channels_;  // their records' contents, for the summary
  std::vector<std::byte> chunk_;                            // the records of the chunk being filled
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;  // time, offset
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  bool closed_ = false;
};

}  // namespace robstride::mcap
