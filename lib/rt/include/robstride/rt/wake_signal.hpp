// SPDX-License-Identifier: Apache-2.0
#pragma once

// An eventfd other threads raise to wake the bus thread out of its wait
// (bus_thread.hpp): a request, an e-stop. Raising it is one write(2): no lock,
// no allocation, safe from any thread; the bus thread lowers it before it
// looks for work, so a raise after that is never lost.

namespace robstride::rt {

class WakeSignal {
 public:
  WakeSignal();
  WakeSignal(const WakeSignal&) = delete;
  WakeSignal& operator=(const WakeSignal&) = delete;
  WakeSignal(WakeSignal&&) = delete;
  WakeSignal& operator=(WakeSignal&&) = delete;
  ~WakeSignal();

  void raise() const noexcept;
  void lower() const noexcept;
  // Readable while raised.
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  int fd_;
};

}  // namespace robstride::rt
