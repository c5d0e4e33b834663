// SPDX-License-Identifier: Apache-2.0
// robstridectl diagnostics says how old each sample is, and marks an old one stale: a hung
// daemon's last sample must not pass for a live one.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sstream>

#include "robstride/client/views.hpp"
#include "telemetry_commands.hpp"

namespace dds = robstride::dds;

namespace {

dds::msg::BusDiagnostics sample() {
  dds::msg::BusDiagnostics d{};
  dds::set_text(d.bus, "left");
  dds::set_text(d.can_interface, "can0");
  return d;
}

}  // namespace

TEST_CASE("a 13 s old diagnostics sample is said to be stale, with its age") {
  std::ostringstream out;
  robstridectl::print_diagnostics(sample(), 13'000'000'000, false, out);
  CHECK_THAT(out.str(),
             Catch::StartsWith("STALE: this sample of bus left is 13.0 s old") && Catch::Contains("(13.0 s ago)"));
  std::ostringstream as_json;
  robstridectl::print_diagnostics(sample(), 13'000'000'000, true, as_json);
  const auto j = nlohmann::json::parse(as_json.str());
  CHECK(j["stale"] == true);
  CHECK(j["age_ms"] == 13000.0);
}

TEST_CASE("a fresh diagnostics sample gives its age and no warning") {
  std::ostringstream out;
  robstridectl::print_diagnostics(sample(), 400'000'000, false, out);
  CHECK_THAT(out.str(),
             Catch::StartsWith("bus left (can0) at ") && Catch::Contains("(0.4 s ago)") && !Catch::Contains("STALE"));
  CHECK(robstride::client::kStaleDiagnosticsNs > 400'000'000);
}
