// SPDX-License-Identifier: Apache-2.0
#include "robstride/rt/spsc_queue.hpp"

#include <pthread.h>
#include <semaphore.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <future>
#include <thread>

namespace {

using robstride::rt::FixedSpscQueue;
using robstride::rt::SpscQueue;

// A thread parked by SIGUSR1 stays inside its handler until released: wherever it was, in the
// middle of a push or a pop included. That is what preemption does to a SCHED_OTHER producer
// beside a SCHED_FIFO consumer, for as long as the scheduler pleases.
sem_t parked;
sem_t released;

void park(int /*signal*/) {
  sem_post(&parked);
  while (sem_wait(&released) != 0) {
  }
}

struct ParkingSignal {
  ParkingSignal() {
    sem_init(&parked, 0, 0);
    sem_init(&released, 0, 0);
    struct sigaction action {};
    action.sa_handler = park;
    sigemptyset(&action.sa_mask);
    sigaction(SIGUSR1, &action, &previous);
  }
  ~ParkingSignal() {
    sigaction(SIGUSR1, &previous, nullptr);
    sem_destroy(&parked);
    sem_destroy(&released);
  }
  ParkingSignal(const ParkingSignal&) = delete;
  ParkingSignal& operator=(const ParkingSignal&) = delete;
  ParkingSignal(ParkingSignal&&) = delete;
  ParkingSignal& operator=(ParkingSignal&&) = delete;
  struct sigaction previous {};
};

constexpr int kRounds = 3000;

// Parks `busy` (looping over its side of the queue) at an arbitrary instruction, then runs
// `other_side` (which must return) from a second thread, kRounds times. A queue whose
// operations wait for each other never returns once the park lands inside an operation.
template <typename Busy, typename OtherSide>
void check_other_side_always_returns(Busy busy, OtherSide other_side) {
  const ParkingSignal signal;
  std::atomic<bool> stop{false};
  std::thread busy_thread([&] {
    while (!stop.load(std::memory_order_relaxed)) {
      busy();
    }
  });
  auto rounds = std::async(std::launch::async, [&] {
    for (int round = 0; round < kRounds; ++round) {
      pthread_kill(busy_thread.native_handle(), SIGUSR1);
      while (sem_wait(&parked) != 0) {
      }
      other_side();
      sem_post(&released);
    }
  });
  // Not a timing assertion: a deadline that turns a hang (the defect) into a failure message.
  if (rounds.wait_for(std::chrono::seconds(60)) != std::future_status::ready) {
    FAIL_CHECK("a thread parked inside a queue operation stalled the other side for 60 s");
    std::_Exit(EXIT_FAILURE);  // the stalled thread cannot be joined
  }
  stop.store(true);
  busy_thread.join();
}

template <typename Queue>
void check_neither_side_waits_for_the_other(Queue& queue) {
  SECTION("a producer parked mid-push does not stall the consumer") {
    std::uint64_t next = 0;
    std::uint64_t expected = 0;
    bool in_order = true;
    check_other_side_always_returns(
        [&] {
          if (queue.try_push(next)) {
            ++next;
          }
        },
        [&] {
          std::uint64_t value = 0;
          while (queue.try_pop(value)) {
            in_order = in_order && value == expected++;
          }
        });
    CHECK(in_order);
    CHECK(expected > 0);
  }
  SECTION("a consumer parked mid-pop does not stall the producer") {
    std::uint64_t value = 0;
    std::uint64_t pushed = 0;
    check_other_side_always_returns([&] { static_cast<void>(queue.try_pop(value)); },
                                    [&] {
                                      while (queue.try_push(pushed)) {
                                        ++pushed;
                                      }
                                    });
    CHECK(pushed > 0);
  }
}

}  // namespace

TEST_CASE("the run-time-sized queue: neither side waits for the other", "[spsc]") {
  SpscQueue<std::uint64_t> queue(16);
  check_neither_side_waits_for_the_other(queue);
}

TEST_CASE("the fixed-size queue: neither side waits for the other", "[spsc]") {
  FixedSpscQueue<std::uint64_t, 16> queue;
  check_neither_side_waits_for_the_other(queue);
}

TEST_CASE("the queues hold exactly their capacity and keep order", "[spsc]") {
  SpscQueue<int> runtime_sized(5);
  FixedSpscQueue<int, 8> fixed;
  for (int i = 0; i < 5; ++i) {
    REQUIRE(runtime_sized.try_push(i));
  }
  CHECK_FALSE(runtime_sized.try_push(5));
  for (int i = 0; i < 8; ++i) {
    REQUIRE(fixed.try_push(i));
  }
  CHECK_FALSE(fixed.try_push(8));
  int value = -1;
  REQUIRE(runtime_sized.try_pop(value));
  CHECK(value == 0);
  CHECK(runtime_sized.try_push(5));
  CHECK_FALSE(runtime_sized.try_push(6));
  for (int i = 0; i < 8; ++i) {
    REQUIRE(fixed.try_pop(value));
    CHECK(value == i);
  }
  CHECK(fixed.empty());
  CHECK_FALSE(fixed.try_pop(value));
}
