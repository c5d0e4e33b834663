#include "robstride/can/bus_lock.hpp"

#include "errno_text.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

namespace robstride::can {

namespace {

std::string lock_path(std::string_view interface, const std::string& directory) {
  return fmt::format("{}/{}.lock", directory, interface);
}

std::optional<LockOwner> read_owner(const std::string& path) {
  std::ifstream in(path);
  LockOwner owner;
  if (!(in >> owner.pid)) {
    return std::nullopt;
  }
  in >> owner.program;
  return owner;
}

}  // namespace

std::string BusLock::default_directory() {
  const char* dir = std::getenv("ROBSTRIDE_LOCK_DIR");  // NOLINT(concurrency-mt-unsafe): read before threads start
  return dir != nullptr && *dir != '\0' ? std::string(dir) : std::string("/run/robstrided");
}

Result<BusLock, std::string> BusLock::acquire(std::string_view interface, std::string_view program,
                                              const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  const std::string path = lock_path(interface, directory);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return fmt::format(
        "cannot create the lock file {} for CAN interface '{}': {}; run as root or the robstrided "
        "service user, or set ROBSTRIDE_LOCK_DIR to a writable directory",
        path, interface, errno_text(errno));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error != EWOULDBLOCK) {
      return fmt::format("cannot lock {}: {}", path, errno_text(error));
    }
    const auto holder = read_owner(path);
    return fmt::format(
        "CAN interface '{}' is owned by {} (PID {}, lock {}); stop it first "
        "(systemctl stop robstrided) or go through the running daemon",
        interface, holder ? holder->program : std::string("another process"), holder ? holder->pid : 0, path);
  }
  const std::string content = fmt::format("{} {}\n", getpid(), program);
  if (ftruncate(fd, 0) != 0 || ::write(fd, content.data(), content.size()) != static_cast<ssize_t>(content.size())) {
    const int error = errno;
    ::close(fd);
    return fmt::format("cannot write the lock file {}: {}", path, errno_text(error));
  }
  return BusLock(fd, path);
}

std::optional<LockOwner> BusLock::owner(std::string_view interface, const std::string& directory) {
  const std::string path = lock_path(interface, directory);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return std::nullopt;
  }
  // A shared lock succeeds only when nobody holds the exclusive one.
  const bool free = flock(fd, LOCK_SH | LOCK_NB) == 0;
  ::close(fd);
  if (free) {
    return std::nullopt;
  }
  auto holder = read_owner(path);
  return holder ? holder : std::optional<LockOwner>(LockOwner{0, "another process"});
}

BusLock::BusLock(BusLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

BusLock& BusLock::operator=(BusLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

BusLock::~BusLock() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

}  // namespace robstride::can
