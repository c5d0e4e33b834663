// SPDX-License-Identifier: Apache-2.0
// A stand-in for systemd's notification socket: binds a datagram socket at the given
// path and prints every assignment it receives on its own line, flushed at once.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    return std::fputs("usage: notify_listener SOCKET_PATH\n", stderr) < 0 ? 1 : 2;
  }
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, argv[1], sizeof(address.sun_path) - 1);
  unlink(argv[1]);
  if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    std::perror("notify_listener: bind");
    return 1;
  }
  std::array<char, 4096> buffer{};
  while (true) {
    const ssize_t n = recv(fd, buffer.data(), buffer.size(), 0);
    if (n < 0) {
      return 1;
    }
    const std::string message(buffer.data(), static_cast<std::size_t>(n));
    if (std::printf("%s\n", message.c_str()) < 0 || std::fflush(stdout) != 0) {
      return 1;
    }
  }
}
