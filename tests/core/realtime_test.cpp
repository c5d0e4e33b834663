// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <thread>

#include "robstride/core/realtime.hpp"

using namespace robstride;

TEST_CASE("an affinity to a CPU that does not exist is refused, explained, and the thread runs on") {
  std::thread worker([] {});
  core::RealtimeSettings settings;
  settings.cpus = {1000};
  const auto problems = core::apply_thread_realtime(worker, settings);
  worker.join();
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].find("CPU affinity [1000] refused") != std::string::npos);
  CHECK(problems[0].find("running on every CPU") != std::string::npos);
}

TEST_CASE("nothing asked, nothing changed, nothing reported") {
  std::thread worker([] {});
  const auto problems = core::apply_thread_realtime(worker, core::RealtimeSettings{});
  worker.join();
  CHECK(problems.empty());
  CHECK(core::apply_memory_lock(core::RealtimeSettings{}).empty());
}
