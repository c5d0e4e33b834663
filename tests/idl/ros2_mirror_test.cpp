// SPDX-License-Identifier: Apache-2.0
// idl/ros2/robstride_msgs must mirror idl/robstride_msgs.idl field for field
// (name, order, type), or a ROS 2 node reads garbage. This fails when they drift.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;  // (type in ROS spelling, name)

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ros_type(const std::string& idl) {
  static const std::map<std::string, std::string> kTypes = {
      {"string", "string"}, {"boolean", "bool"},  {"float", "float32"}, {"double", "float64"},
      {"int8", "int8"},     {"uint8", "uint8"},   {"int16", "int16"},   {"uint16", "uint16"},
      {"int32", "int32"},   {"uint32", "uint32"}, {"int64", "int64"},   {"uint64", "uint64"}};
  const auto it = kTypes.find(idl);
  if (it != kTypes.end()) {
    return it->second;
  }
  return !idl.empty() && idl.back() == '_' ? idl.substr(0, idl.size() - 1) : "?" + idl;
}

// Every @final struct of the IDL, its fields in ROS spelling.
std::map<std::string, Fields> idl_structs(const std::string& text) {
  std::map<std::string, Fields> out;
  const std::regex structure(R"(@final struct (\w+)_ \{([^}]*)\};)");
  const std::regex sequence(R"(sequence<(\w+),\s*(\d+)>\s+(\w+);)");
  const std::regex bounded_string(R"(string<(\d+)>\s+(\w+);)");
  const std::regex array(R"((\w+)\s+(\w+)\[(\d+)\];)");
  const std::regex plain(R"((\w+)\s+(\w+);)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), structure); it != std::sregex_iterator(); ++it) {
    Fields fields;
    std::istringstream body((*it)[2].str());
    for (std::string line; std::getline(body, line);) {
      line = line.substr(0, line.find("//"));
      std::smatch m;
      if (std::regex_search(line, m, bounded_string)) {
        fields.emplace_back("string<=" + m[1].str(), m[2]);
      } else if (std::regex_search(line, m, sequence)) {
        fields.emplace_back(ros_type(m[1]) + "[<=" + m[2].str() + "]", m[3]);
      } else if (std::regex_search(line, m, array)) {
        fields.emplace_back(ros_type(m[1]) + "[" + m[3].str() + "]", m[2]);
      } else if (std::regex_search(line, m, plain)) {
        fields.emplace_back(ros_type(m[1]), m[2]);
      }
    }
    out[(*it)[1]] = fields;
  }
  return out;
}

// The fields of a .msg file: "type name" lines; comments and constants skipped.
Fields msg_fields(const std::string& text) {
  Fields fields;
  std::istringstream in(text);
  const std::regex field(R"(^\s*([\w/\[\]<=]+)\s+(\w+)\s*$)");
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    std::smatch m;
    if (line.find('=') == std::string::npos || line.find("<=") != std::string::npos) {
      if (std::regex_match(line, m, field)) {
        fields.emplace_back(m[1], m[2]);
      }
    }
  }
  return fields;
}

using Constants = std::map<std::string, int>;

// Every IDL module NAME_Constants: its uint8 constants, by struct NAME.
std::map<std::string, Constants> idl_constants(const std::string& text) {
  std::map<std::string, Constants> out;
  const std::regex module(R"(module (\w+)_Constants \{([^}]*)\};)");
  const std::regex constant(R"(const uint8 (\w+) = (\d+);)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), module); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2].str();
    Constants& constants = out[(*it)[1]];
    for (auto c = std::sregex_iterator(body.begin(), body.end(), constant); c != std::sregex_iterator(); ++c) {
      constants[(*c)[1]] = std::stoi((*c)[2]);
    }
  }
  return out;
}

// The "uint8 NAME=VALUE" constants of a .msg file.
Constants msg_constants(const std::string& text) {
  Constants constants;
  const std::regex constant(R"(^uint8 (\w+)=(\d+)\s*$)");
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, constant)) {
      constants[m[1]] = std::stoi(m[2]);
    }
  }
  return constants;
}

}  // namespace

TEST_CASE("every IDL struct has a .msg with the same fields in the same order, and nothing else") {
  const std::filesystem::path idl_dir = ROBSTRIDE_IDL_DIR;
  const auto structs = idl_structs(read(idl_dir / "robstride_msgs.idl"));
  REQUIRE(structs.size() == 13);
  const std::filesystem::path msg_dir = idl_dir / "ros2" / "robstride_msgs" / "msg";
  const std::string package_cmake = read(idl_dir / "ros2" / "robstride_msgs" / "CMakeLists.txt");
  for (const auto& [name, fields] : structs) {
    INFO("struct " << name << "_");
    const auto path = msg_dir / (name + ".msg");
    REQUIRE(std::filesystem::exists(path));
    CHECK(msg_fields(read(path)) == fields);
    CHECK(package_cmake.find("msg/" + name + ".msg") != std::string::npos);
  }
  std::size_t msg_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(msg_dir)) {
    INFO("file " << entry.path().filename());
    CHECK(structs.count(entry.path().stem().string()) == 1);
    ++msg_files;
  }
  CHECK(msg_files == structs.size());
}

TEST_CASE("every .msg constant is an IDL constant of the same value, and the other way round") {
  const std::filesystem::path idl_dir = ROBSTRIDE_IDL_DIR;
  const auto constants = idl_constants(read(idl_dir / "robstride_msgs.idl"));
  REQUIRE(constants.size() == 3);
  const std::filesystem::path msg_dir = idl_dir / "ros2" / "robstride_msgs" / "msg";
  for (const auto& entry : std::filesystem::directory_iterator(msg_dir)) {
    const std::string name = entry.path().stem().string();
    INFO("file " << entry.path().filename());
    const Constants in_msg = msg_constants(read(entry.path()));
    const auto in_idl = constants.find(name);
    CHECK(in_msg == (in_idl == constants.end() ? Constants{} : in_idl->second));
  }
}

TEST_CASE("the mirror check notices a drifted field") {
  const auto structs = idl_structs("@final struct A_ {\n  uint8 id;\n  sequence<B_, 4> items;\n};\n");
  REQUIRE(structs.count("A") == 1);
  CHECK(msg_fields("uint8 id\nB[<=4] items\n") == structs.at("A"));
  CHECK_FALSE(msg_fields("uint16 id\nB[<=4] items\n") == structs.at("A"));
  CHECK_FALSE(msg_fields("B[<=4] items\nuint8 id\n") == structs.at("A"));
  CHECK(msg_fields("uint8 MODE=3\nuint8 id\nB[<=4] items\n") == structs.at("A"));  // constants are not fields
  const auto bounded = idl_structs("@final struct C_ {\n  string<63> name;\n};\n");
  CHECK(msg_fields("string<=63 name\n") == bounded.at("C"));
  CHECK_FALSE(msg_fields("string name\n") == bounded.at("C"));
  CHECK(idl_constants("module C_Constants {\n  const uint8 A = 1;\n};\n").at("C") == msg_constants("uint8 A=1\n"));
  CHECK_FALSE(idl_constants("module C_Constants {\n  const uint8 A = 1;\n};\n").at("C") ==
              msg_constants("uint8 A=2\n"));
}
