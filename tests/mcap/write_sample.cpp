// SPDX-License-Identifier: Apache-2.0
// Writes the MCAP file mcap_test.sh reads back with an independent reader: two schemas, three
// channels, messages over several chunks, and one channel that never carries a message.
#include <fstream>
#include <iostream>
#include <string>

#include "robstride/mcap/writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_sample FILE\n";
    return 2;
  }
  std::ofstream file(argv[1], std::ios::binary);
  robstride::mcap::Writer writer(file, {"ros2", "robstride mcap test", 256});
  const auto text = writer.add_schema("test/msg/Text", "ros2msg", "string data\n");
  const auto empty = writer.add_schema("test/msg/Empty", "ros2msg", "");
  const auto a = writer.add_channel(text, "/a", "cdr", {{"offered_qos_profiles", ""}});
  const auto b = writer.add_channel(text, "/b", "cdr", {{"offered_qos_profiles", ""}, {"note", "second"}});
  writer.add_channel(empty, "/never", "cdr", {{"offered_qos_profiles", ""}});
  // std_msgs/String-like CDR: the encapsulation header, then the string with its length and NUL.
  const auto cdr_of = [](const std::string& s) {
    std::string bytes{'\0', '\1', '\0', '\0'};
    const auto n = static_cast<std::uint32_t>(s.size() + 1);
    for (int i = 0; i < 4; ++i) {
      bytes.push_back(static_cast<char>((n >> (8 * i)) & 0xFFU));
    }
    return bytes + s + '\0';
  };
  for (int i = 0; i < 100; ++i) {
    const std::string cdr = cdr_of("message " + std::to_string(i));
    const std::uint64_t time = std::uint64_t{1'000'000'000} + static_cast<std::uint64_t>(i) * std::uint64_t{1'000'000};
    writer.write(i % 3 == 0 ? b : a, time, time - 500, std::as_bytes(std::span(cdr.data(), cdr.size())));
  }
  writer.close();
  return writer.good() ? 0 : 1;
}
