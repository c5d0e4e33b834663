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
  const std::regex array(R"((\w+)\s+(\w+)\[(\d+)\];)");
  const std::regex plain(R"((\w+)\s+(\w+);)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), structure); it != std::sregex_iterator(); ++it) {
    Fields fields;
    std::istringstream body((*it)[2].str());
    for (std::string line; std::getline(body, line);) {
      line = line.substr(0, line.find("//"));
      std::smatch m;
      if (std::regex_search(line, m, sequence)) {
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
    if (line.find('=') == std::string::npos || line.find("[<=") != std::string::npos) {
      if (std::regex_match(line, m, field)) {
        fields.emplace_back(m[1], m[2]);
      }
    }
  }
  return fields;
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

TEST_CASE("the mirror check notices a drifted field") {
  const auto structs = idl_structs("@final struct A_ {\n  uint8 id;\n  sequence<B_, 4> items;\n};\n");
  REQUIRE(structs.count("A") == 1);
  CHECK(msg_fields("uint8 id\nB[<=4] items\n") == structs.at("A"));
  CHECK_FALSE(msg_fields("uint16 id\nB[<=4] items\n") == structs.at("A"));
  CHECK_FALSE(msg_fields("B[<=4] items\nuint8 id\n") == structs.at("A"));
  CHECK(msg_fields("uint8 MODE=3\nuint8 id\nB[<=4] items\n") == structs.at("A"));  // constants are not fields
}
