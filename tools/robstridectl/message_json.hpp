// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/protocol/models.hpp"

namespace robstridectl {

// The decoded fields of a message as JSON: comm_type, type, motor_id, host_id
// (null where the frame does not carry one) and the fields that apply.
nlohmann::ordered_json message_to_json(const robstride::protocol::Message& message, robstride::protocol::Model model);

// The same for a frame of the MIT protocol: protocol "mit", command (the manual's number, 0 for a
// reply), type, motor_id, host_id and the fields that apply.
nlohmann::ordered_json mit_message_to_json(const robstride::protocol::mit::Message& message,
                                           robstride::protocol::Model model);

// One line for a person: the same fields as key=value pairs with units.
std::string json_to_text_line(const nlohmann::ordered_json& fields);

}  // namespace robstridectl
