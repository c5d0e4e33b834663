#include "robstride/core/bus_thread.hpp"

#include <pthread.h>
#include <sys/prctl.h>

#include <ctime>

#include "robstride/clock/clock.hpp"
#include "robstride/clock/thread_name.hpp"
#include "robstride/core/realtime.hpp"

namespace robstride::core {

BusThread::BusThread(BusLoop& loop, std::int64_t stop_timeout_ns) : loop_(loop), stop_timeout_ns_(stop_timeout_ns) {}

BusThread::~BusThread() {
  if (thread_.joinable()) {
    request_shutdown();
    thread_.join();
  }
}

std::vector<std::string> BusThread::start(const RealtimeSettings& realtime) {
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
  name_thread(thread_, "bus:" + loop_.settings().name);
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
  std::int64_t stop_started = 0;
  loop_.begin(clock.now_ns());
  while (true) {
    const std::int64_t now = clock.now_ns();
    const std::int64_t next = loop_.step(now);
    last_step_ns_.store(clock.now_ns(), std::memory_order_relaxed);
    if (shutdown_.load(std::memory_order_acquire)) {
      if (stop_started == 0) {
        loop_.request_estop(true);
        stop_started = now;
      } else {
        bool all = true;
        for (std::size_t i = 0; i < loop_.motor_count(); ++i) {
          const MotorStatus& s = loop_.channel(i).status();
          all = all && s.feedback_ns > stop_started && s.motor_mode == protocol::MotorMode::reset;
        }
        if (all || now - stop_started > stop_timeout_ns_) {
          break;
        }
      }
    }
    sleep_until_ns(next);
  }
  report_.motors = loop_.motor_count();
  for (std::size_t i = 0; i < loop_.motor_count(); ++i) {
    const MotorStatus& s = loop_.channel(i).status();
    if (s.feedback_ns > stop_started && s.motor_mode == protocol::MotorMode::reset) {
      ++report_.confirmed;
    } else {
      report_.unconfirmed.push_back(loop_.channel(i).settings().name);
    }
  }
  running_.store(false, std::memory_order_release);
}

}  // namespace robstride::core
