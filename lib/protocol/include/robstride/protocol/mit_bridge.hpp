// SPDX-License-Identifier: Apache-2.0
// The daemon speaks the private protocol's vocabulary (messages.hpp) to every motor; for a motor
// on the MIT protocol this bridge turns each message into the MIT frame that does the same, and
// each MIT reply into the private message that says the same. Where the private protocol streams
// a reference as a parameter write (loc_ref, spd_ref), the MIT protocol has a command that also
// carries the mode's limit: the bridge keeps the limit last written and sends it along.
#pragma once

#include <cstdint>
#include <optional>

#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::protocol::mit {

// What the bridge remembers of one MIT-protocol motor.
struct BridgeState {
  float speed_limit = 0;    // limit_spd last written (rad/s): command 10's speed
  float current_limit = 0;  // limit_cur last written (A): command 11's current limit
  // A stopped motor's status showed a fault whose word has not been read: the next stop asks for it.
  bool fault_word_wanted = false;
  bool fault_word_read = false;
};

using BridgeResult = Result<Message, Error>;

// Neither allocates; not noexcept only because std::visit may throw on a valueless variant.
//
// The MIT message for a host→motor private-protocol message. Refused (no_equivalent) where the
// MIT protocol has none: the version query, baud changes, current-mode references (iq_ref), run
// modes other than MIT, CSP and velocity, and every reply. GetDeviceId (the daemon's poll of a
// silent motor) becomes a stop: the MIT protocol has no side-effect-free request that proves a
// motor is there, and a stop is what a silent motor gets anyway.
BridgeResult to_mit(const protocol::Message& message, BridgeState& state);

// The private-protocol message for an MIT reply; nullopt for host→motor messages. A status reply
// becomes feedback whose fault field holds feedback_fault::mit_fault_flag when the motor flags a
// fault; one without flags (StatusLayout::temperature16) reads as reset, so it never confirms an
// enable. A write's echo becomes ParamWriteEcho, never a read: it does not verify anything.
std::optional<protocol::Message> from_mit(const Message& reply, BridgeState& state);

}  // namespace robstride::protocol::mit
