// SPDX-License-Identifier: Apache-2.0
#include "robstride/client/daemon_client.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>
#include <thread>
#include <utility>

#include "robstride/core/admin.hpp"
#include "robstride/dds/client_id.hpp"
#include "robstride/dds/wire.hpp"

namespace robstride::client {

using Clock = std::chrono::steady_clock;

namespace {

// The daemon says "nothing sent" with NaN.
std::optional<double> sent(float value) { return std::isnan(value) ? std::nullopt : std::optional<double>(value); }

std::chrono::duration<double> seconds(double s) { return std::chrono::duration<double>(s); }

dds::Qos request_writer_qos(const security::Identity* identity) {
  dds::Qos q = dds::Qos::with(dds::qos::request);
  if (identity != nullptr) {
    q.partition(identity->request_partition());
  }
  return q;
}

}  // namespace

DaemonClient::DaemonClient(int domain, const std::string& prefix, double timeout_s, const security::Identity* identity,
                           std::string_view program)
    : domain_(domain),
      prefix_(prefix),
      identity_(identity == nullptr
                    ? std::string()
                    : fmt::format(" as identity {} ({})", identity->name, dds::role_name(identity->role))),
      timeout_s_(timeout_s),
      client_id_(dds::unique_client_id(program)),
      names_(prefix),
      participant_(static_cast<dds_domainid_t>(domain), identity == nullptr ? nullptr : &identity->files),
      state_topic_(participant_, robstride_msgs_msg_dds__BusState__desc, names_.state, dds::Qos()),
      request_topic_(participant_, robstride_msgs_msg_dds__Request__desc, names_.request, dds::Qos()),
      reply_topic_(participant_, robstride_msgs_msg_dds__Reply__desc, names_.reply, dds::Qos()),
      diagnostics_topic_(participant_, robstride_msgs_msg_dds__BusDiagnostics__desc, names_.diagnostics, dds::Qos()),
      events_topic_(participant_, robstride_msgs_msg_dds__Event__desc, names_.events, dds::Qos()),
      parameters_topic_(participant_, robstride_msgs_msg_dds__Parameters__desc, names_.parameters, dds::Qos()),
      state_(participant_, state_topic_, dds::Qos::with(dds::qos::state)),
      requests_(participant_, request_topic_, request_writer_qos(identity)),
      replies_(participant_, reply_topic_, dds::Qos::with(dds::qos::reply)),
      diagnostics_(participant_, diagnostics_topic_, dds::Qos::with(dds::qos::diagnostics)),
      events_(participant_, events_topic_, dds::Qos::with(dds::qos::events)),
      parameters_(participant_, parameters_topic_, dds::Qos::with(dds::qos::parameters)),
      reply_writers_(replies_.handle(), names_.reply, prefix),
      state_writers_(state_.handle(), names_.state, prefix),
      event_writers_(events_.handle(), names_.events, prefix),
      diagnostics_writers_(diagnostics_.handle(), names_.diagnostics, prefix),
      parameter_writers_(parameters_.handle(), names_.parameters, prefix) {
  if (identity == nullptr || identity->role == dds::Role::controller || identity->role == dds::Role::operator_role) {
    dds::Topic topic(participant_, robstride_msgs_msg_dds__Command__desc, names_.command, dds::Qos());
    dds::Writer<dds::msg::Command> writer(participant_, topic, dds::Qos::with(dds::qos::command_writer));
    commands_.emplace(CommandSide{std::move(topic), std::move(writer)});
  }
}

void DaemonClient::refresh_writers() {
  const std::int64_t now_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  for (dds::DaemonWriters* writers :
       {&reply_writers_, &state_writers_, &event_writers_, &diagnostics_writers_, &parameter_writers_}) {
    writers->refresh(now_ns);
  }
}

void DaemonClient::collect_warnings() {
  for (dds::DaemonWriters* writers :
       {&reply_writers_, &state_writers_, &event_writers_, &diagnostics_writers_, &parameter_writers_}) {
    for (std::string& warning : writers->take_warnings()) {
      warnings_.add(std::move(warning));
    }
  }
}

std::vector<std::string> DaemonClient::take_warnings() {
  collect_warnings();
  return warnings_.take();
}

std::string DaemonClient::unreachable_message() const {
  return fmt::format(
      "no robstrided answered on DDS domain {} with topic prefix {}{} within {:.3g} s; is it running "
      "(systemctl status robstrided), and do both use the same CYCLONEDDS_URI, --domain and --prefix{}?",
      domain_, prefix_, identity_, timeout_s_,
      identity_.empty() ? ", and is its DDS Security off (a secured daemon needs --identity)"
                        : ", and is the daemon secured with this keystore (a secured daemon talks only to identities "
                          "of its own CA, an unsecured one to no secured client)");
}

bool DaemonClient::wait_matched() {
  const auto end = Clock::now() + seconds(timeout_s_);
  while (requests_.matched_readers() == 0 || replies_.matched_writers() == 0) {
    if (Clock::now() > end) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::size_t DaemonClient::take_state(const std::function<void(const BusView&)>& visit) {
  refresh_writers();
  const std::size_t taken = state_.take_with_writer([&](const dds::msg::BusState& s, dds_instance_handle_t writer) {
    if (!state_writers_.from_daemon(writer)) {
      return;
    }
    BusView view;
    view.bus = s.bus;
    view.sequence = s.sequence_number;
    view.wall_ns = s.wall_ns;
    for (std::uint32_t i = 0; i < s.motors._length; ++i) {
      const auto& m = s.motors._buffer[i];
      view.motors.push_back(MotorView{s.bus,
                                      m.name,
                                      m.id,
                                      dds::wire::control_mode(m.mode),
                                      dds::wire::lifecycle(m.lifecycle),
                                      m.run_mode,
                                      m.configured,
                                      m.fault_bits,
                                      m.fault_word,
                                      m.warning_word,
                                      m.position,
                                      m.velocity,
                                      m.torque,
                                      m.temperature,
                                      m.feedback_age_ns,
                                      m.applied_sequence,
                                      m.model,
                                      m.clamped_setpoints,
                                      m.next_slot_ns,
                                      sent(m.sent_position),
                                      sent(m.sent_velocity),
                                      sent(m.sent_current)});
    }
    visit(view);
  });
  collect_warnings();
  return taken;
}

std::vector<BusView> DaemonClient::buses() {
  std::map<std::string, BusView> seen;
  const auto end = Clock::now() + seconds(timeout_s_);
  std::optional<Clock::time_point> first;
  // After the first sample, listen a little longer: every bus publishes at its own rate.
  while (Clock::now() < end && (!first || Clock::now() - *first < std::chrono::milliseconds(300))) {
    take_state([&](const BusView& view) {
      seen[view.bus] = view;
      if (!first) {
        first = Clock::now();
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::vector<BusView> out;
  out.reserve(seen.size());
  for (auto& [name, view] : seen) {
    out.push_back(std::move(view));
  }
  return out;
}

std::optional<MotorIdentity> DaemonClient::identify(const std::string& motor) {
  // The daemon's motors do not change while a command runs: one wait for the state serves every call.
  if (identified_buses_.empty()) {
    identified_buses_ = buses();
  }
  for (const auto& bus : identified_buses_) {
    for (const auto& m : bus.motors) {
      if (m.name == motor || where(m) == motor) {
        return MotorIdentity{m.name, where(m), m.id, m.model, true};
      }
    }
  }
  return std::nullopt;
}

std::optional<DiagnosticsView> DaemonClient::diagnostics(const std::string& bus) {
  take_diagnostics([](const dds::msg::BusDiagnostics&) {});
  const auto it = latest_diagnostics_.find(bus);
  return it == latest_diagnostics_.end() ? std::nullopt : std::optional<DiagnosticsView>(it->second);
}

std::optional<std::string> DaemonClient::bus_on_interface(const std::string& interface) {
  const auto end = Clock::now() + seconds(timeout_s_);
  while (Clock::now() < end) {
    diagnostics("");
    for (const auto& [bus, view] : latest_diagnostics_) {
      if (view.interface == interface) {
        return bus;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

std::optional<std::uint64_t> DaemonClient::post(dds::msg::Request r) {
  if (!wait_matched()) {
    return std::nullopt;
  }
  dds::set_text(r.client_id, client_id_);
  r.request_id = ++request_id_;
  if (!requests_.write(r)) {
    return std::nullopt;
  }
  return r.request_id;
}

std::size_t DaemonClient::take_replies(const std::function<void(std::uint64_t request_id, const ReplyView&)>& visit) {
  refresh_writers();
  std::size_t taken = 0;
  replies_.take_with_writer([&](const dds::msg::Reply& reply, dds_instance_handle_t writer) {
    if (client_id_ != reply.client_id || !reply_writers_.from_daemon(writer)) {
      return;
    }
    ReplyView v;
    if (const auto status = dds::wire::admin_status(reply.status)) {
      v.status = *status;
      v.message = reply.message;
    } else {
      v.status = core::AdminStatus::rejected;
      v.message = fmt::format("the daemon answered with status {}, which this client does not know (update it): {}",
                              reply.status, reply.message);
    }
    v.value = reply.value;
    v.expected = reply.expected;
    std::copy(std::begin(reply.version), std::end(reply.version), v.version.begin());
    v.probed = reply.probed;
    v.to_probe = reply.to_probe;
    for (std::uint32_t k = 0; k < reply.found._length; ++k) {
      ReplyView::Found f;
      f.id = reply.found._buffer[k].id;
      f.host_id = reply.found._buffer[k].host_id;
      std::copy(std::begin(reply.found._buffer[k].uid), std::end(reply.found._buffer[k].uid), f.uid.begin());
      f.mit = reply.found._buffer[k].protocol == robstride_msgs_msg_dds__Request_Constants_PROTOCOL_MIT;
      v.found.push_back(f);
    }
    visit(reply.request_id, v);
    ++taken;
  });
  collect_warnings();
  return taken;
}

std::optional<ReplyView> DaemonClient::contest_refusal() const {
  if (!reply_writers_.contested()) {
    return std::nullopt;
  }
  ReplyView refused;
  refused.status = core::AdminStatus::rejected;
  refused.message = reply_writers_.contest_message();
  return refused;
}

std::optional<ReplyView> DaemonClient::ask(dds::msg::Request r, const std::function<void(const ReplyView&)>& progress) {
  // Scans report progress; their final reply may take the whole id range.
  const double wait = dds::wire::admin_op(r.op) == core::AdminOp::scan ? 120.0 : timeout_s_ + 2.0;
  const auto asked = post(r);
  if (!asked) {
    return std::nullopt;
  }
  const auto end = Clock::now() + seconds(wait);
  std::optional<ReplyView> final_reply;
  while (!final_reply && Clock::now() < end) {
    take_replies([&](std::uint64_t request_id, const ReplyView& v) {
      if (request_id != *asked) {
        return;
      }
      if (v.status == core::AdminStatus::progress) {
        if (progress) {
          progress(v);
        }
      } else {
        final_reply = v;
      }
    });
    if (!final_reply) {
      if (auto refused = contest_refusal()) {
        return refused;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return final_reply;
}

std::optional<std::string> DaemonClient::take_own_refusal() {
  refresh_writers();
  // The daemon names the client in every refusal; ids are unique for all time, so an old event never matches.
  const std::string mine = fmt::format("client '{}'", client_id_);
  std::optional<std::string> refusal;
  events_.take_with_writer([&](const dds::msg::Event& e, dds_instance_handle_t writer) {
    const std::string message = std::string(dds::text_of(e.message));
    if (!refusal && dds::text_of(e.kind) == "rejected_command" && message.find(mine) != std::string::npos &&
        event_writers_.from_daemon(writer)) {
      refusal = message;
    }
  });
  collect_warnings();
  return refusal;
}

std::size_t DaemonClient::take_events(const std::function<void(const EventView&)>& visit) {
  refresh_writers();
  std::size_t taken = 0;
  events_.take_with_writer([&](const dds::msg::Event& e, dds_instance_handle_t writer) {
    if (event_writers_.from_daemon(writer)) {
      visit(EventView{e.bus, e.motor, e.kind, e.message, e.wall_ns});
      ++taken;
    }
  });
  collect_warnings();
  return taken;
}

std::size_t DaemonClient::take_serialized(
    Recorded topic, const std::function<void(std::span<const std::byte> cdr, std::int64_t written_ns)>& visit) {
  refresh_writers();
  std::size_t taken = 0;
  const auto from = [&](auto& reader, dds::DaemonWriters& writers) {
    reader.take_serialized([&](std::span<const std::byte> cdr, dds_instance_handle_t writer, dds_time_t written) {
      if (writers.from_daemon(writer)) {
        visit(cdr, written);
        ++taken;
      }
    });
  };
  switch (topic) {
    case Recorded::state:
      from(state_, state_writers_);
      break;
    case Recorded::events:
      from(events_, event_writers_);
      break;
    case Recorded::diagnostics:
      from(diagnostics_, diagnostics_writers_);
      break;
    case Recorded::parameters:
      from(parameters_, parameter_writers_);
      break;
  }
  collect_warnings();
  return taken;
}

std::size_t DaemonClient::take_parameters(const std::function<void(const dds::msg::Parameters&)>& visit) {
  refresh_writers();
  std::size_t taken = 0;
  parameters_.take_with_writer([&](const dds::msg::Parameters& p, dds_instance_handle_t writer) {
    if (parameter_writers_.from_daemon(writer)) {
      visit(p);
      ++taken;
    }
  });
  collect_warnings();
  return taken;
}

std::size_t DaemonClient::take_diagnostics(const std::function<void(const dds::msg::BusDiagnostics&)>& visit) {
  refresh_writers();
  std::size_t taken = 0;
  diagnostics_.take_with_writer([&](const dds::msg::BusDiagnostics& d, dds_instance_handle_t writer) {
    if (diagnostics_writers_.from_daemon(writer)) {
      latest_diagnostics_[d.bus] = DiagnosticsView{
          d.bus,      d.can_interface, d.bus_state,      d.bus_load,   d.period_error_p99_ns, d.period_error_max_ns,
          d.overruns, d.error_frames,  d.frames_dropped, d.send_failed};
      visit(d);
      ++taken;
    }
  });
  collect_warnings();
  return taken;
}

bool DaemonClient::send(dds::msg::MotorSetpoint setpoint) {
  dds::msg::Command c{};
  dds::set_text(c.client_id, client_id_);
  c.sequence_number = ++sequence_;
  c.setpoints = {1, 1, &setpoint, false};
  return commands_ && commands_->writer.write(c);
}

}  // namespace robstride::client
