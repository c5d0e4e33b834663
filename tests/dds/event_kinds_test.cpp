// SPDX-License-Identifier: Apache-2.0
// Every event kind the daemon can publish is named in the IDL's comment and in the docs' table,
// and the names are unique and fit the IDL's string<31>.
#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "robstride/dds/event_kinds.hpp"

namespace dds = robstride::dds;

namespace {

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The comment above Event_'s kind field.
std::string idl_kind_comment() {
  const std::string idl = text_of(std::string(ROBSTRIDE_SOURCE_DIR) + "/idl/robstride_msgs.idl");
  const std::size_t event = idl.find("struct Event_");
  REQUIRE(event != std::string::npos);
  const std::size_t kind = idl.find("string<31> kind;", event);
  REQUIRE(kind != std::string::npos);
  return idl.substr(event, kind - event);
}

}  // namespace

TEST_CASE("every event kind is unique and fits Event_.kind") {
  std::set<std::string_view> names;
  for (const auto& entry : dds::kEventKinds) {
    CHECK(names.insert(entry.name).second);
    CHECK(entry.name.size() <= 31);
    CHECK_FALSE(entry.meaning.empty());
    CHECK(dds::event_kind_name(entry.value) == entry.name);
  }
}

TEST_CASE("the IDL and docs/dds-interface.md name every event kind") {
  const std::string comment = idl_kind_comment();
  const std::string docs = text_of(std::string(ROBSTRIDE_SOURCE_DIR) + "/docs/dds-interface.md");
  for (const auto& entry : dds::kEventKinds) {
    const std::string name(entry.name);
    INFO(name);
    CHECK(
        (comment.find(" " + name + ",") != std::string::npos || comment.find(" " + name + " (") != std::string::npos));
    CHECK(docs.find("| `" + name + "` |") != std::string::npos);
  }
}
