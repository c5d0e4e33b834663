// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/bus_thread.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/prctl.h>

#include <algorithm>
#include <array>
#include <ctime>
#include <utility>

#include "robstride/clock/clock.hpp"
#include "robstride/core/realtime.hpp"
#include "robstride/rt/thread_name.hpp"

namespace robstride::core {

namespace {

enum class Woken : std::uint8_t { deadline, port, signal };

// Until `deadline_ns`, or until the port has frames or events (when `watch_port`), or the loop's
// wake signal was raised: a reply is taken when it arrives, a request or an e-stop when it is made.
Woken wait_for_work(const BusLoop& loop, const MonotonicClock& clock, std::int64_t deadline_ns,
                    bool watch_port) noexcept {
  const std::int64_t left = deadline_ns - clock.now_ns();
  if (left <= 0) {
    return Woken::deadline;
  }
  constexpr std::int64_t kNsPerSecond = 1'000'000'000;
  const timespec timeout{static_cast<time_t>(left / kNsPerSecond), static_cast<long>(left % kNsPerSecond)};
  std::array<pollfd, 2> fds{pollfd{loop.wake_signal().fd(), POLLIN, 0}, pollfd{loop.port_wait_fd(), POLLIN, 0}};
  if (ppoll(fds.data(), watch_port ? 2 : 1, &timeout, nullptr) <= 0) {
    return Woken::deadline;
  }
  if (fds[0].revents == 0) {
    return Woken::port;
  }
  // Only a wait that saw the signal lowers it: a step that always did paid a read(2) each.
  loop.wake_signal().lower();
  return Woken::signal;
}

// A port descriptor that stays readable with nothing to take would keep the thread spinning:
// after this many such wake-ups in a row the port is left out of the wait for a millisecond
// (the wake signal, and so an e-stop, still wakes it).
constexpr int kIdleWakeupsBeforeBackoff = 8;
constexpr std::int64_t kIdleBackoffNs = 1'000'000;

// Frames that were nobody's business on this bus: from ids no motor is configured at, to another
// host, or not RobStride frames at all.
std::uint64_t ignored_frames(const BusLoopStats& s) noexcept {
  return s.foreign_frames + s.untrusted_frames + s.decode_errors;
}

}  // namespace

BusThread::BusThread(BusLoop& loop, ThreadDeathHandler on_death, std::int64_t stop_timeout_ns)
    : loop_(loop),
      stop_timeout_ns_(stop_timeout_ns),
      name_("bus:" + loop.settings().name),
      on_death_(std::move(on_death)) {}

BusThread::~BusThread() {
  if (thread_.joinable()) {
    request_shutdown();
    thread_.join();
  }
}

std::vector<std::string> BusThread::start(const RealtimeSettings& realtime) {
  thread_ = std::thread([this] { run(); });
  rt::name_thread(thread_, name_);
  return apply_thread_realtime(thread_, realtime);
}

std::int64_t BusThread::cpu_time_ns() noexcept {
  clockid_t clock_id{};
  timespec used{};
  if (!thread_.joinable() || pthread_getcpuclockid(thread_.native_handle(), &clock_id) != 0 ||
      clock_gettime(clock_id, &used) != 0) {
    return 0;
  }
  return static_cast<std::int64_t>(used.tv_sec) * 1'000'000'000 + used.tv_nsec;
}

ShutdownReport BusThread::join() {
  if (thread_.joinable()) {
    thread_.join();
  }
  return report_;
}

void BusThread::run() noexcept {
  // Without SCHED_FIFO every sleep may end 50 µs late; ask for 1 ns of slack.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const MonotonicClock clock;
  StopProgress stop;
  loop_.begin(clock.now_ns());
  run_guarded(name_, on_death_, [&] { drive(clock, stop, true); });
  if (!stop.done) {
    // Something escaped the loop: the motors are still this thread's to stop, and it stops them.
    shutdown_.store(true, std::memory_order_release);
    drive(clock, stop, false);
  }
  report_.motors = loop_.motor_count();
  for (std::size_t i = 0; i < loop_.motor_count(); ++i) {
    const MotorStatus& s = loop_.channel(i).status();
    if (s.feedback_ns > stop.started_ns && s.motor_mode == protocol::MotorMode::reset) {
      ++report_.confirmed;
    } else if ((stop.offline & (std::uint64_t{1} << i)) != 0) {
      report_.offline.push_back(loop_.channel(i).settings().name);
    } else {
      report_.unconfirmed.push_back(loop_.channel(i).settings().name);
    }
  }
}

void BusThread::drive(const MonotonicClock& clock, StopProgress& stop, bool fault_points) {
  int idle_wakeups = 0;
  int ignored_wakeups = 0;  // port wake-ups since the last due time that brought only ignored frames
  Woken woken = Woken::deadline;
  while (true) {
    if (fault_points) {
      fault_point(name_);
    }
    const std::int64_t now = clock.now_ns();
    const std::uint64_t received = loop_.stats().frames_received;
    const std::uint64_t ignored = ignored_frames(loop_.stats());
    const std::int64_t next = loop_.step(now);
    const std::uint64_t arrived = loop_.stats().frames_received - received;
    const bool idle = woken == Woken::port && arrived == 0;
    idle_wakeups = idle ? idle_wakeups + 1 : 0;
    if (woken == Woken::deadline) {
      ignored_wakeups = 0;
    } else if (woken == Woken::port && arrived > 0 && ignored_frames(loop_.stats()) - ignored == arrived) {
      ++ignored_wakeups;
    }
    last_step_ns_.store(clock.now_ns(), std::memory_order_relaxed);
    if (shutdown_.load(std::memory_order_acquire)) {
      if (stop.started_ns == 0) {
        stop.started_ns = now;
        for (std::size_t i = 0; i < loop_.motor_count(); ++i) {
          const bool offline = loop_.channel(i).status().lifecycle == Lifecycle::offline;
          stop.offline |= offline ? std::uint64_t{1} << i : 0U;
        }
        loop_.estop_for_shutdown();  // after the look at who is offline: the e-stop changes every lifecycle
      } else {
        bool all = true;
        for (std::size_t i = 0; i < loop_.motor_count(); ++i) {
          const MotorStatus& s = loop_.channel(i).status();
          const bool offline = (stop.offline & (std::uint64_t{1} << i)) != 0;
          all = all && (offline || (s.feedback_ns > stop.started_ns && s.motor_mode == protocol::MotorMode::reset));
        }
        if (all || now - stop.started_ns > stop_timeout_ns_) {
          stop.done = true;
          return;
        }
      }
    }
    if (ignored_wakeups > kIgnoredWakeupsPerSlot) {
      // A flood from other nodes: what it sent waits in the port for the next due time, where the
      // step takes it with the motors' replies (the wake signal, and so an e-stop, still wakes it).
      woken = wait_for_work(loop_, clock, next, false);
    } else if (const std::int64_t gather = loop_.gather_until_ns(); gather > clock.now_ns()) {
      // The open cycles' replies are taken together at their round trip (ReplyGather).
      woken = wait_for_work(loop_, clock, std::min(next, gather), false);
    } else if (idle_wakeups < kIdleWakeupsBeforeBackoff) {
      woken = wait_for_work(loop_, clock, next, true);
    } else {
      idle_wakeups = 0;
      woken = wait_for_work(loop_, clock, std::min(next, clock.now_ns() + kIdleBackoffNs), false);
    }
  }
}

}  // namespace robstride::core
