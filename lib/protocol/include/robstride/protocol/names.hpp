// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

#include "robstride/protocol/messages.hpp"

namespace robstride::protocol {

// snake_case names used in JSON output and logs.
std::string_view message_type_name(const Message& message);  // "feedback", "param_read_reply", …
std::string_view mode_name(MotorMode mode) noexcept;         // "reset", "calibration", "run"
std::string_view baud_name(Baud baud) noexcept;              // "1M", "500k", …
std::string_view protocol_name(Protocol protocol) noexcept;  // "private", "canopen", "mit"
std::string version_string(const FirmwareVersion& version);  // "0.3.1.41"

// The communication type a message travels as.
std::uint8_t comm_type_of(const Message& message);

}  // namespace robstride::protocol
