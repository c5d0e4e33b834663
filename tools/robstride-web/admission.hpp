// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>

namespace robstride_web {

// Who may hold what of the gateway, by the client's address: HTTP connections that are not yet a
// WebSocket (pending), and WebSocket sessions. Idle or slow clients from one address cannot take
// every place, and sessions without the token cannot take the share kept for those with it, so
// the operator always gets in. Counts only; the server closes what is refused. One thread.
class Admission {
 public:
  struct Limits {
    std::size_t pending = 64;                     // HTTP connections not yet a WebSocket, from everyone
    std::size_t pending_per_address = 8;          // of those, from one address (a browser opens about 6)
    std::size_t sessions = 16;                    // WebSocket sessions, from everyone
    std::size_t reserved_for_authenticated = 4;   // of those, never taken by a session without the token
    std::size_t unauthenticated_per_address = 4;  // sessions without the token from one address
  };
  // --max-clients N: a quarter kept for sessions with the token (none for a read-only gateway), and
  // a quarter (at least 2) for one address's sessions without it, unless `per_address` says.
  static Limits for_sessions(std::size_t sessions, bool has_token, std::size_t per_address = 0);

  enum class Refusal { none, pending_full, pending_address_full, sessions_full, unauthenticated_full, address_full };

  explicit Admission(const Limits& limits) : limits_(limits) {}

  // Counted when not refused; each counted one is ended exactly once.
  Refusal open_connection(const std::string& address);
  void end_connection(const std::string& address);
  Refusal open_session(const std::string& address, bool authenticated);
  // An open session of `address` without the token sent the right one.
  void authenticate_session(const std::string& address);
  void end_session(const std::string& address, bool authenticated);

  [[nodiscard]] const Limits& limits() const noexcept { return limits_; }
  [[nodiscard]] std::size_t pending() const noexcept { return pending_; }
  [[nodiscard]] std::size_t sessions() const noexcept { return sessions_; }
  [[nodiscard]] std::size_t unauthenticated() const noexcept { return unauthenticated_; }
  // Addresses with something counted: bounded by the connections and sessions open.
  [[nodiscard]] std::size_t addresses() const noexcept { return by_address_.size(); }

  // The refusal as the client (and the log) is told it.
  [[nodiscard]] std::string describe(Refusal refusal, const std::string& address) const;

 private:
  struct Counts {
    std::size_t pending = 0;
    std::size_t unauthenticated = 0;
  };
  void forget_if_empty(const std::string& address);

  Limits limits_;
  std::size_t pending_ = 0;
  std::size_t sessions_ = 0;
  std::size_t unauthenticated_ = 0;
  std::map<std::string, Counts> by_address_;
};

// One place Admission counted (open_connection or open_session said none), held by the connection
// or session that has it: destroyed, it frees the place. It shares the Admission, so a session that
// outlives the server (a handler destroyed with the io_context) still frees it safely.
class AdmissionTicket {
 public:
  enum class Kind { connection, session };
  AdmissionTicket(std::shared_ptr<Admission> admission, std::string address, Kind kind, bool authenticated)
      : admission_(std::move(admission)), address_(std::move(address)), kind_(kind), authenticated_(authenticated) {}
  AdmissionTicket(const AdmissionTicket&) = delete;
  AdmissionTicket& operator=(const AdmissionTicket&) = delete;
  AdmissionTicket(AdmissionTicket&&) = delete;
  AdmissionTicket& operator=(AdmissionTicket&&) = delete;
  ~AdmissionTicket() {
    if (kind_ == Kind::connection) {
      admission_->end_connection(address_);
    } else {
      admission_->end_session(address_, authenticated_);
    }
  }
  // A session that sent the right token: it no longer holds a place without it.
  void authenticate() {
    if (kind_ == Kind::session && !authenticated_) {
      admission_->authenticate_session(address_);
      authenticated_ = true;
    }
  }
  [[nodiscard]] const std::string& address() const noexcept { return address_; }

 private:
  std::shared_ptr<Admission> admission_;
  std::string address_;
  Kind kind_;
  bool authenticated_;
};

}  // namespace robstride_web
