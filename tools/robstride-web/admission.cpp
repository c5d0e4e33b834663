// SPDX-License-Identifier: Apache-2.0
#include "admission.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace robstride_web {

Admission::Limits Admission::for_sessions(std::size_t sessions, bool has_token, std::size_t per_address) {
  Limits l;
  l.sessions = sessions;
  l.reserved_for_authenticated = has_token ? sessions / 4 : 0;
  l.unauthenticated_per_address = per_address > 0 ? per_address : std::max<std::size_t>(2, sessions / 4);
  return l;
}

Admission::Refusal Admission::open_connection(const std::string& address) {
  if (pending_ >= limits_.pending) {
    return Refusal::pending_full;
  }
  Counts& counts = by_address_[address];
  if (counts.pending >= limits_.pending_per_address) {
    return Refusal::pending_address_full;  // the entry exists: it holds those pending
  }
  ++counts.pending;
  ++pending_;
  return Refusal::none;
}

void Admission::end_connection(const std::string& address) {
  --pending_;
  --by_address_[address].pending;
  forget_if_empty(address);
}

Admission::Refusal Admission::open_session(const std::string& address, bool authenticated) {
  if (sessions_ >= limits_.sessions) {
    return Refusal::sessions_full;
  }
  if (!authenticated) {
    if (unauthenticated_ + limits_.reserved_for_authenticated >= limits_.sessions) {
      return Refusal::unauthenticated_full;
    }
    const auto it = by_address_.find(address);
    if (it != by_address_.end() && it->second.unauthenticated >= limits_.unauthenticated_per_address) {
      return Refusal::address_full;
    }
    ++by_address_[address].unauthenticated;
    ++unauthenticated_;
  }
  ++sessions_;
  return Refusal::none;
}

void Admission::authenticate_session(const std::string& address) {
  --unauthenticated_;
  --by_address_[address].unauthenticated;
  forget_if_empty(address);
}

void Admission::end_session(const std::string& address, bool authenticated) {
  --sessions_;
  if (!authenticated) {
    authenticate_session(address);  // the same bookkeeping: it no longer holds an unauthenticated place
  }
}

void Admission::forget_if_empty(const std::string& address) {
  const auto it = by_address_.find(address);
  if (it != by_address_.end() && it->second.pending == 0 && it->second.unauthenticated == 0) {
    by_address_.erase(it);
  }
}

std::string Admission::describe(Refusal refusal, const std::string& address) const {
  switch (refusal) {
    case Refusal::none:
      return "admitted";
    case Refusal::pending_full:
      return fmt::format("{} HTTP connections are waiting for their request, the most this gateway holds",
                         limits_.pending);
    case Refusal::pending_address_full:
      return fmt::format("{} HTTP connections from {} are waiting for their request, the most one address may hold",
                         limits_.pending_per_address, address);
    case Refusal::sessions_full:
      return fmt::format("{} WebSocket clients are open, the most this gateway serves (--max-clients)",
                         limits_.sessions);
    case Refusal::unauthenticated_full:
      return fmt::format(
          "{} WebSocket clients without the token are open, the most it serves; {} more are kept for clients that "
          "send the token when they connect",
          limits_.sessions - limits_.reserved_for_authenticated, limits_.reserved_for_authenticated);
    case Refusal::address_full:
      return fmt::format(
          "{} WebSocket clients without the token are open from {}, the most one address may have "
          "(--max-clients-per-address); close one, or connect with the token",
          limits_.unauthenticated_per_address, address);
  }
  return "refused";
}

}  // namespace robstride_web
