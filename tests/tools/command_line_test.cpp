// SPDX-License-Identifier: Apache-2.0
#include "command_line.hpp"

#include <catch2/catch.hpp>
#include <map>
#include <string>
#include <vector>

#include "command_suggestion.hpp"

namespace {

using robstridectl::CommandLine;

// Every leaf subcommand's path: "param get", "status", …
void collect_leaves(const CLI::App& app, const std::string& path, std::vector<std::string>& leaves) {
  const auto subs = app.get_subcommands([](const CLI::App*) { return true; });
  if (subs.empty()) {
    leaves.push_back(path);
    return;
  }
  for (const CLI::App* sub : subs) {
    collect_leaves(*sub, path.empty() ? sub->get_name() : path + " " + sub->get_name(), leaves);
  }
}

// The words of `path` and a value for each required option and positional, so that it parses.
std::vector<std::string> minimal_command(CLI::App& app, const std::string& path) {
  std::vector<std::string> words;
  CLI::App* sub = &app;
  for (std::size_t start = 0; start < path.size();) {
    const std::size_t end = std::min(path.find(' ', start), path.size());
    words.push_back(path.substr(start, end - start));
    sub = sub->get_subcommand(words.back());
    start = end + 1;
  }
  for (const CLI::Option* option : sub->get_options()) {
    if (!option->get_required()) {
      continue;
    }
    // What each validated positional accepts; "1" for the rest. The file is one that exists
    // wherever the test runs (__FILE__ is relative to the build directory under ccache).
    const std::map<std::string, std::string> valid{{"file", "/proc/self/exe"}, {"shell", "bash"}, {"mode", "mit"}};
    const auto known = valid.find(option->get_name());
    const std::string value = known != valid.end() ? known->second : "1";
    if (option->get_positional() && option->get_lnames().empty() && option->get_snames().empty()) {
      words.push_back(value);
    } else {
      words.push_back("--" + option->get_lnames().front());
      words.push_back(value);
    }
  }
  return words;
}

// CLI11 takes the words last first.
void parse(CLI::App& app, const std::vector<std::string>& words) {
  std::vector<std::string> reversed(words.rbegin(), words.rend());
  app.parse(reversed);
}

}  // namespace

TEST_CASE("every subcommand chooses exactly one action of its own", "[cli]") {
  CLI::App probe;
  CommandLine probe_line;
  robstridectl::define_command_line(probe, probe_line);
  std::vector<std::string> leaves;
  collect_leaves(probe, "", leaves);
  REQUIRE(leaves.size() > 25);
  for (const std::string& leaf : leaves) {
    CAPTURE(leaf);
    CLI::App app;
    app.require_subcommand(1);
    app.fallthrough();
    CommandLine c;
    robstridectl::define_command_line(app, c);
    const std::vector<std::string> words = minimal_command(app, leaf);
    CAPTURE(words);
    REQUIRE_NOTHROW(parse(app, words));
    CHECK(c.action.name == leaf);
    const int chosen = (c.action.run ? 1 : 0) + (c.action.request ? 1 : 0) + (c.action.daemon ? 1 : 0);
    CHECK(chosen == 1);
    CHECK((!c.action.offline || c.action.run));
  }
}

TEST_CASE("what each kind of command needs", "[cli]") {
  CLI::App app;
  app.fallthrough();
  CommandLine c;
  robstridectl::define_command_line(app, c);
  SECTION("status needs the daemon") {
    parse(app, {"status"});
    CHECK(c.action.daemon);
  }
  SECTION("param get is a request, to the daemon or to --direct's bus") {
    parse(app, {"--direct", "can0", "param", "get", "1", "mechPos"});
    CHECK(c.action.request);
    CHECK(c.direct.interface == "can0");
  }
  SECTION("scan names a bus of the daemon, or routes itself in MotorBridge's form") {
    parse(app, {"scan", "arm"});
    CHECK(c.action.request);
    CLI::App other;
    CommandLine d;
    robstridectl::define_command_line(other, d);
    parse(other, {"scan", "--vendor", "robstride", "--channel", "can0"});
    CHECK(d.action.run);
    CHECK_FALSE(d.action.offline);
  }
  SECTION("param list and decode need nothing") {
    parse(app, {"param", "list"});
    CHECK(c.action.offline);
  }
}

TEST_CASE("a mistyped command gets the nearest one and the list", "[cli]") {
  CLI::App app;
  CommandLine c;
  robstridectl::define_command_line(app, c);
  const auto top = robstridectl::unknown_command(app, {"scna"});
  REQUIRE(top);
  CHECK(top->word == "scna");
  const std::string message = robstridectl::unknown_command_message(*top);
  CHECK_THAT(message, Catch::Contains("'scna' is not a command; did you mean 'scan'?"));
  CHECK_THAT(message, Catch::Contains("status"));

  const auto nested = robstridectl::unknown_command(app, {"--domain", "3", "param", "lst", "x"});
  REQUIRE(nested);
  CHECK_THAT(robstridectl::unknown_command_message(*nested),
             Catch::Contains("'param lst' is not a command; did you mean 'param list'?"));

  CHECK_FALSE(robstridectl::unknown_command(app, {"--direct", "can0", "status", "shoulder"}));
  CHECK_FALSE(robstridectl::unknown_command(app, {"--json"}));
  const auto far = robstridectl::unknown_command(app, {"frobnicate"});
  REQUIRE(far);
  CHECK_THAT(robstridectl::unknown_command_message(*far), !Catch::Contains("did you mean"));
}
