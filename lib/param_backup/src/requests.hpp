// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>

#include "robstride/client/requester.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/param_backup/param_backup.hpp"

namespace robstride::param_backup::detail {

inline std::optional<client::ReplyView> ask(client::Requester& requester, core::AdminOp op, const std::string& motor,
                                            std::uint16_t index = 0, double value = 0, bool verify = false) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  r.param = index;
  r.value = value;
  r.verify = verify;
  return requester.ask(r);
}

// No reply at all: the requester is unreachable; a reply that is not ok: the motor's answer.
inline Failure failure_of(const std::optional<client::ReplyView>& reply, const client::Requester& requester) {
  return reply ? Failure{Failure::Kind::motor, reply->message}
               : Failure{Failure::Kind::unreachable, requester.unreachable_message()};
}

}  // namespace robstride::param_backup::detail
