// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/bus_lock.hpp"

#include "errno_text.hpp"
#include "robstride/can/interfaces.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace robstride::can {

namespace {

std::string lock_path(std::string_view interface, const std::string& directory) {
  return fmt::format("{}/{}.lock", directory, interface);
}

constexpr const char* kRuntimeDirectory = "/run/robstrided";

std::optional<LockOwner> owner_from_file(const std::string& path) {
  std::ifstream in(path);
  LockOwner owner;
  if (!(in >> owner.pid)) {
    return std::nullopt;
  }
  in >> owner.program;
  return owner;
}

std::string program_of(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/comm", pid));
  std::string name;
  return std::getline(in, name) ? name : std::string("another process");
}

// The process that holds the flock on `path` now, from /proc/locks: the file's own text is only
// what its last writer said, and anyone who can open the file can flock it without writing.
std::optional<LockOwner> owner_from_kernel(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return std::nullopt;
  }
  const std::string device_inode =
      fmt::format("{:02x}:{:02x}:{}", major(st.st_dev), minor(st.st_dev), static_cast<unsigned long>(st.st_ino));
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    std::istringstream fields(line);
    std::string id, kind, advisory, mode, where;
    pid_t pid = 0;
    if (fields >> id >> kind >> advisory >> mode >> pid >> where && kind == "FLOCK" && where == device_inode) {
      return LockOwner{pid, program_of(pid)};
    }
  }
  return std::nullopt;
}

// A process other than this one with `path` open: who holds a lock whose locker has exited
// (`flock FILE` locks on behalf of the shell that keeps the file open).
std::optional<pid_t> process_with_open(const std::string& path) {
  std::error_code ec;
  const auto target = std::filesystem::canonical(path, ec);
  for (const auto& process : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = process.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stol(name) == getpid()) {
      continue;
    }
    std::error_code fd_ec;
    for (const auto& fd : std::filesystem::directory_iterator(process.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      if (std::filesystem::read_symlink(fd.path(), link_ec) == target && !link_ec) {
        return static_cast<pid_t>(std::stol(name));
      }
    }
  }
  return std::nullopt;
}

std::optional<LockOwner> holder_of(const std::string& path) {
  auto written = owner_from_file(path);
  auto holder = owner_from_kernel(path);
  if (holder && !std::filesystem::exists(fmt::format("/proc/{}", holder->pid))) {
    const auto keeper = process_with_open(path);
    holder = keeper ? std::optional<LockOwner>(LockOwner{*keeper, program_of(*keeper)}) : std::nullopt;
  }
  if (!holder) {
    return written;
  }
  if (written && written->pid == holder->pid) {
    holder->program = written->program;  // the file is right: its name says more than /proc's comm
  }
  return holder;
}

// The executable lies under the build tree it was compiled in: only then may tests move the lock.
bool running_from_build_tree() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  const std::string tree = std::string(ROBSTRIDE_BUILD_TREE) + "/";
  return !ec && exe.rfind(tree, 0) == 0;
}

}  // namespace

std::string BusLock::default_directory() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): read before threads start
  const char* dir = std::getenv("ROBSTRIDE_TEST_LOCK_DIR");
  if (dir != nullptr && *dir != '\0' && running_from_build_tree()) {
    return dir;
  }
  return kRuntimeDirectory;
}

Result<BusLock, std::string> BusLock::acquire(std::string_view interface, std::string_view program,
                                              const std::string& directory) {
  const std::string key = bus_lock_key(interface);
  if (const auto problem = interface_name_problem(key)) {
    return fmt::format("no lock taken: {}", *problem);
  }
  if (::mkdir(directory.c_str(), 0750) == 0) {
    ::chmod(directory.c_str(), 0750);  // whatever the umask
  }
  const std::string path = lock_path(key, directory);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0640);
  if (fd < 0) {
    return fmt::format(
        "cannot create the lock file {} for CAN interface '{}': {}; run as root or as the robstrided "
        "service user (the directory is theirs, mode 0750)",
        path, interface, errno_text(errno));
  }
  ::fchmod(fd, 0640);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error != EWOULDBLOCK) {
      return fmt::format("cannot lock {}: {}", path, errno_text(error));
    }
    const auto holder = holder_of(path);
    return fmt::format(
        "{} '{}' is owned by {} (PID {}, lock {}); stop it first "
        "(systemctl stop robstrided) or go through the running daemon",
        serial_path(interface) ? "serial adapter" : "CAN interface", interface,
        holder ? holder->program : std::string("another process"), holder ? holder->pid : 0, path);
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
  const std::string key = bus_lock_key(interface);
  if (interface_name_problem(key)) {
    return std::nullopt;
  }
  const std::string path = lock_path(key, directory);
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
  auto holder = holder_of(path);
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
