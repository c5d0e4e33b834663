#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "robstride/can/bus_lock.hpp"

using robstride::can::BusLock;

namespace {

std::string temp_lock_dir() {
  char templ[] = "/tmp/robstride-lock-XXXXXX";
  const char* dir = mkdtemp(templ);
  REQUIRE(dir != nullptr);
  return dir;
}

}  // namespace

TEST_CASE("the lock is exclusive and names its holder") {
  const std::string dir = temp_lock_dir();
  auto first = BusLock::acquire("can0", "robstrided", dir);
  REQUIRE(first.ok());
  const auto second = BusLock::acquire("can0", "robstridectl", dir);
  REQUIRE_FALSE(second.ok());
  CHECK_THAT(second.error(),
             Catch::Contains("owned by robstrided") && Catch::Contains("PID " + std::to_string(getpid())));
  const auto owner = BusLock::owner("can0", dir);
  REQUIRE(owner.has_value());
  CHECK(owner->pid == getpid());
  CHECK(owner->program == "robstrided");
  CHECK(BusLock::acquire("can1", "robstrided", dir).ok());
  std::filesystem::remove_all(dir);
}

TEST_CASE("releasing the lock frees the interface") {
  const std::string dir = temp_lock_dir();
  {
    auto held = BusLock::acquire("can0", "robstrided", dir);
    REQUIRE(held.ok());
  }
  CHECK_FALSE(BusLock::owner("can0", dir).has_value());
  CHECK(BusLock::acquire("can0", "robstrided", dir).ok());
  std::filesystem::remove_all(dir);
}

TEST_CASE("a second process is refused with the owner's PID, and a killed owner frees the lock") {
  const std::string dir = temp_lock_dir();
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    auto held = BusLock::acquire("can0", "robstrided", dir);
    const char ok = held.ok() ? 'y' : 'n';
    static_cast<void>(write(ready[1], &ok, 1));
    pause();
    _exit(0);
  }
  char ok = 0;
  REQUIRE(read(ready[0], &ok, 1) == 1);
  REQUIRE(ok == 'y');
  const auto refused = BusLock::acquire("can0", "robstridectl", dir);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains("PID " + std::to_string(child)));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  CHECK(BusLock::acquire("can0", "robstridectl", dir).ok());
  close(ready[0]);
  close(ready[1]);
  std::filesystem::remove_all(dir);
}

TEST_CASE("an unwritable lock directory is reported with what to do") {
  const auto result = BusLock::acquire("can0", "robstrided", "/proc/no-such-dir");
  REQUIRE_FALSE(result.ok());
  CHECK_THAT(result.error(), Catch::Contains("ROBSTRIDE_LOCK_DIR"));
}
