// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include "robstride/can/bus_lock.hpp"

using robstride::can::BusLock;

namespace {

std::string temp_lock_dir() {
  char templ[] = "/tmp/robstride-lock-XXXXXX";
  const char* dir = mkdtemp(templ);
  REQUIRE(dir != nullptr);
  return dir;
}

// A child process that runs `take_lock` (true: it holds the lock) and then waits to be killed.
class LockHolder {
 public:
  explicit LockHolder(const std::function<bool()>& take_lock) {
    REQUIRE(pipe(ready_) == 0);
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      const char ok = take_lock() ? 'y' : 'n';
      if (write(ready_[1], &ok, 1) != 1) {
        _exit(1);  // the parent's read then ends at end-of-file and fails
      }
      pause();
      _exit(0);
    }
    close(ready_[1]);  // only the child writes: a child that exits without writing gives end-of-file
    ready_[1] = -1;
    char ok = 0;
    REQUIRE(read(ready_[0], &ok, 1) == 1);
    REQUIRE(ok == 'y');
  }
  ~LockHolder() { kill_now(); }
  LockHolder(const LockHolder&) = delete;
  LockHolder& operator=(const LockHolder&) = delete;
  LockHolder(LockHolder&&) = delete;
  LockHolder& operator=(LockHolder&&) = delete;

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  void kill_now() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      close(ready_[0]);
      pid_ = 0;
    }
  }

 private:
  int ready_[2] = {-1, -1};
  pid_t pid_ = 0;
};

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
  LockHolder child([&dir] {
    static std::optional<robstride::Result<BusLock, std::string>> held;  // kept until the child is killed
    held.emplace(BusLock::acquire("can0", "robstrided", dir));
    return held->ok();
  });
  const auto refused = BusLock::acquire("can0", "robstridectl", dir);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains("PID " + std::to_string(child.pid())));
  child.kill_now();
  CHECK(BusLock::acquire("can0", "robstridectl", dir).ok());
  std::filesystem::remove_all(dir);
}

TEST_CASE("an unwritable lock directory is reported with what to do") {
  const auto result = BusLock::acquire("can0", "robstrided", "/proc/no-such-dir");
  REQUIRE_FALSE(result.ok());
  CHECK_THAT(result.error(), Catch::Contains("run as root or as the robstrided service user"));
}

TEST_CASE("the holder named is the process that holds the lock, not what the file says") {
  const std::string dir = temp_lock_dir();
  const std::string path = dir + "/can0.lock";
  {
    std::ofstream stale(path);
    stale << "99999 robstrided\n";  // a previous owner's text, left behind
  }
  // What `flock -n /run/robstrided/can0.lock sleep` does: the lock, without a word in the file.
  LockHolder child([&path] {
    const int fd = open(path.c_str(), O_RDONLY);
    return fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0;
  });
  const auto refused = BusLock::acquire("can0", "robstrided", dir);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error(), Catch::Contains("PID " + std::to_string(child.pid())) && !Catch::Contains("99999"));
  const auto owner = BusLock::owner("can0", dir);
  REQUIRE(owner);
  CHECK(owner->pid == child.pid());
  child.kill_now();
  std::filesystem::remove_all(dir);
}

TEST_CASE("an interface name that is not one is refused before any file is made") {
  const std::string dir = temp_lock_dir();
  for (const char* name : {"../../etc/passwd", "can0/x", "", ".", "..", "a very long name", "can 0", "can:0"}) {
    INFO(name);
    const auto refused = BusLock::acquire(name, "robstrided", dir);
    REQUIRE_FALSE(refused.ok());
    CHECK_THAT(refused.error(), Catch::Contains("not a network interface name"));
  }
  CHECK(std::filesystem::is_empty(dir));
  CHECK_FALSE(std::filesystem::exists(dir + "/../../etc/passwd.lock"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("the lock directory and files are for the service user and its group only") {
  const std::string parent = temp_lock_dir();
  const std::string dir = parent + "/run";
  const auto held = BusLock::acquire("can0", "robstrided", dir);
  REQUIRE(held.ok());
  struct stat st {};
  REQUIRE(stat(dir.c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0750);
  REQUIRE(stat(held.value().path().c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0640);
  std::filesystem::remove_all(parent);
}
