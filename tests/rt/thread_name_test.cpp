// SPDX-License-Identifier: Apache-2.0
#include "robstride/rt/thread_name.hpp"

#include <pthread.h>

#include <array>
#include <catch2/catch.hpp>
#include <future>
#include <string>
#include <thread>

namespace {

std::string name_of(std::thread& thread) {
  std::array<char, 32> name{};
  pthread_getname_np(thread.native_handle(), name.data(), name.size());
  return name.data();
}

}  // namespace

TEST_CASE("a thread is named for top -H, and a long name is cut to Linux's 15 characters") {
  std::promise<void> done;
  std::thread worker([future = done.get_future()]() mutable { future.wait(); });
  robstride::rt::name_thread(worker, "bus:left_leg");
  CHECK(name_of(worker) == "bus:left_leg");
  robstride::rt::name_thread(worker, "bus:a_very_long_bus_name");
  CHECK(name_of(worker) == "bus:a_very_long");
  done.set_value();
  worker.join();
}
