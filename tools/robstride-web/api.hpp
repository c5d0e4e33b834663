// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "jog.hpp"
#include "robstride/client/daemon_client.hpp"
#include "robstride/dds/messages.hpp"

// The JSON messages of robstride-web's WebSocket API (docs/web.md): what a client may send,
// checked here before anything reaches the daemon, and what the gateway sends.
namespace robstride_web {

inline constexpr int kApiVersion = 1;
inline constexpr int kMaxStateHz = 200;
inline constexpr std::size_t kMaxRequestIdChars = 64;
// A dump of every parameter a backup holds is about 1 KB; the message limit is 16 KiB.
inline constexpr std::size_t kMaxBackupFileChars = std::size_t{12} * 1024;

struct Subscribe {
  int state_hz = 0;  // 0: no state
  bool events = false;
  bool diagnostics = false;
  bool parameters = false;  // the daemon's known parameter values, now and at each change
};

struct Auth {
  std::string token;
};

struct ParamsQuery {
  std::string motor;
};

// The recorder's state and its files (`recordings`).
struct RecordingsQuery {};

// An operation on the daemon: what robstridectl can ask, as one request.
struct Operation {
  std::string id = "null";  // the client's own tag as JSON text, echoed in the reply
  // param_get, param_set, enable, disable, set_mode, zero, save, estop, estop_release, clear_fault;
  // param_dump, param_load; record_start, record_stop
  std::string op;
  robstride::dds::msg::Request request{};
  // Needs the token: everything but param_get, which changes the motor or the daemon, and
  // param_dump, which holds the gateway's one backup slot (a page without it must not keep it busy)
  bool writes = true;
  std::string file;    // param_load: the dump's text
  bool force = false;  // param_load: a dump of another model too
  // Who carries it out: the daemon (one request), Backups (param_dump, param_load: many requests),
  // or the gateway's recorder (record_start, record_stop: none).
  enum class Where : std::uint8_t { daemon, backups, recorder };
  Where where = Where::daemon;
  double seconds = 0;               // record_start
  std::vector<std::string> topics;  // record_start: state, events, diagnostics (empty: all)
};

// Bad input: the reason goes back to the client, with the id when one was readable.
struct Invalid {
  std::string reason;
  std::string id = "null";  // the request's id as JSON text, when it was readable
};

using ClientMessage = std::variant<Subscribe, Auth, ParamsQuery, RecordingsQuery, Operation, Jog, JogStop, Invalid>;

// Parses one text frame. Never throws: anything unusable is an Invalid that says why.
ClientMessage parse_client_message(const std::string& text);

// Server messages.
nlohmann::json welcome_json(bool writes_enabled, bool authorized, bool estop_open,
                            const std::vector<robstride::client::BusView>& layout);
nlohmann::json state_json(const std::vector<robstride::client::BusView>& buses, bool daemon_alive);
nlohmann::json event_json(const robstride::client::EventView& event);
nlohmann::json diagnostics_json(const robstride::dds::msg::BusDiagnostics& diagnostics);
nlohmann::json parameters_json(const robstride::dds::msg::Parameters& parameters);
// The parameter table for `model` (rs-00 …): index, name, type, unit, access, range for that model.
std::optional<nlohmann::json> params_json(const std::string& motor, const std::string& model);
// The daemon's reply to `op`, or, without one, that the daemon could not be reached.
nlohmann::json reply_json(const Operation& op, const std::optional<robstride::client::ReplyView>& reply,
                          const std::string& unreachable);
// A reply the gateway made itself: a backup's outcome (Backups).
nlohmann::json outcome_json(const Operation& op, bool ok, const std::string& status, const std::string& message);
// A reply that never reached the daemon: refused by the gateway (no token, queue full).
nlohmann::json refusal_json(const Operation& op, const std::string& status, const std::string& message);
nlohmann::json error_json(const std::string& reason, const std::string& id);

}  // namespace robstride_web
