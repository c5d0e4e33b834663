// SPDX-License-Identifier: Apache-2.0
#include "intake.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "bridge_qos.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/dds/command_check.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::dds {

namespace {

// Requests one writer may have waiting for a reply; more are answered busy, so that one
// client flooding the request topic leaves room in the buses' queues for the others.
constexpr std::size_t kOutstandingPerWriter = 4;
// Requests waiting for a reply across all writers; also the bound of the table.
constexpr std::size_t kMaxPending = 256;
// A request whose result never came (a result queue overflowed) is forgotten after this:
// longer than the longest operation (a scan of every id, 120 s).
constexpr std::int64_t kPendingExpiryNs = 150'000'000'000;
// How often the intake forgets the sequences of writers that went away.
constexpr std::int64_t kWriterPruneNs = 1'000'000'000;

// The operations an audit trail records: what moves a motor, changes it, or persists.
bool audited(std::uint8_t op) noexcept {
  if (op == wire::kOpEstop || op == wire::kOpEstopRelease) {
    return true;
  }
  const auto admin = wire::admin_op(op);
  if (!admin) {
    return false;
  }
  switch (*admin) {
    case core::AdminOp::write_param:
    case core::AdminOp::zero:
    case core::AdminOp::save:
    case core::AdminOp::enable:
    case core::AdminOp::set_mode:
    case core::AdminOp::set_id:
    case core::AdminOp::set_protocol:
    case core::AdminOp::clear_fault:
      return true;
    default:
      return false;
  }
}

}  // namespace

Intake::Intake(const BridgeSettings& settings, Participant& participant, const Topic& command_topic,
               const Topic& request_topic, std::vector<core::BusInbox> inboxes, NoteChannel& notes,
               FinishedTags& finished)
    : secured_(settings.security.has_value()),
      command_reader_(participant, command_topic, Qos::with(qos::command_reader)),
      request_reader_(participant, request_topic, request_reader_qos(secured_)),
      wake_(participant),
      commands_ready_(command_reader_),
      requests_ready_(request_reader_),
      waitset_(participant),
      inboxes_(std::move(inboxes)),
      notes_(notes),
      finished_(finished),
      scheduler_(inboxes_.size()) {
  waitset_.attach(wake_);
  waitset_.attach(commands_ready_);
  waitset_.attach(requests_ready_);
}

void Intake::run() {
  while (!stopping_.load(std::memory_order_acquire)) {
    core::fault_point(kIntakeThread);
    waitset_.wait(DDS_MSECS(100));
    wake_.reset();
    take_finished();
    command_reader_.take_with_writer([this](const msg::Command& c, dds_instance_handle_t w) { handle_command(c, w); });
    request_reader_.take_with_writer([this](const msg::Request& r, dds_instance_handle_t w) { handle_request(r, w); });
    dispatch();
    submit_own_requests();
    prune_writers();
    notes_.flush();
  }
}

void Intake::submit_own(std::size_t bus, const core::AdminRequest& request) {
  own_requests_.add(bus, request);
  wake_.trigger();
}

void Intake::submit_own_requests() {
  own_requests_.submit_waiting(
      [this](std::size_t bus, const core::AdminRequest& request) { return inboxes_[bus].submit(request); },
      [this](const OwnRequests::Waiting& w) {
        event("", "", EventKind::rejected_request,
              fmt::format("{} for {}: the bus's queue is full (its thread is starved or stuck); kept, and offered "
                          "again every 100 ms until the bus takes it",
                          core::admin_op_name(w.request.op), bus_settings(w.bus).motors[w.request.motor].name),
              IntakeNote::Log::refused);
      });
}

void Intake::take_finished() {
  std::uint64_t tag = 0;
  while (finished_.try_pop(tag)) {
    const auto it = pending_.find(tag);
    if (it == pending_.end()) {
      continue;
    }
    if (it->second.scheduled) {
      scheduler_.finished(it->second.bus);
    }
    pending_.erase(it);
  }
}

void Intake::reply(const std::string& client_id, std::uint64_t request_id, std::uint8_t status, std::string message,
                   std::uint64_t tag) {
  IntakeNote note;
  note.kind = IntakeNote::Kind::reply;
  note.tag = tag;
  note.client_id = client_id;
  note.request_id = request_id;
  note.status = status;
  note.message = std::move(message);
  notes_.send(std::move(note));
}

void Intake::event(std::string bus, std::string motor, EventKind kind, std::string message, IntakeNote::Log log) {
  IntakeNote note;
  note.kind = IntakeNote::Kind::event;
  note.log = log;
  note.bus = std::move(bus);
  note.motor = std::move(motor);
  note.event_kind = kind;
  note.message = std::move(message);
  notes_.send(std::move(note));
}

void Intake::limited_event(EventKind kind, const std::string& bus, const std::string& motor, const std::string& what) {
  std::uint64_t held_back = 0;
  if (!refusal_limiter_.allow(MonotonicClock().now_ns(), held_back)) {
    return;  // counted in the stats; the next one that passes says how many were held back
  }
  event(bus, motor, kind, held_back > 0 ? fmt::format("{} [{} more held back]", what, held_back) : what,
        IntakeNote::Log::refused);
}

void Intake::prune_writers() {
  const std::int64_t now = MonotonicClock().now_ns();
  if (now < next_writer_prune_ns_) {
    return;
  }
  next_writer_prune_ns_ = now + kWriterPruneNs;
  command_sequences_.keep_only(command_reader_.publications());
}

std::optional<Intake::MotorRef> Intake::find_motor(const std::string& name) const {
  const auto colon = name.find(':');
  for (std::size_t b = 0; b < inboxes_.size(); ++b) {
    const core::BusSettings& bus = bus_settings(b);
    for (std::size_t m = 0; m < bus.motors.size(); ++m) {
      const bool by_name = bus.motors[m].name == name;
      const bool by_bus_id = colon != std::string::npos && name.substr(0, colon) == bus.name &&
                             name.substr(colon + 1) == std::to_string(inboxes_[b].current_id(m));
      if (by_name || by_bus_id) {
        return MotorRef{b, m};
      }
    }
  }
  return std::nullopt;
}

std::string Intake::known_motors() const {
  std::vector<std::string> names;
  for (std::size_t b = 0; b < inboxes_.size(); ++b) {
    for (const auto& m : bus_settings(b).motors) {
      names.push_back(m.name);
    }
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

void Intake::handle_command(const msg::Command& command, dds_instance_handle_t writer) {
  ++commands_;
  const std::string client = std::string(dds::text_of(command.client_id));
  const WriterSequences::Seen seen =
      command_sequences_.note(writer, command.sequence_number, MonotonicClock().now_ns());
  if (seen.restarted) {
    // One writer's samples arrive in order: its count went back, so it restarted it. Never a lock-out.
    limited_event(EventKind::sequence_restart, "", "",
                  fmt::format("command from client '{}': sequence restarted at {} (was {}); taken as a new count",
                              client, command.sequence_number, seen.previous));
  }
  for (std::uint32_t i = 0; i < command.setpoints._length; ++i) {
    const msg::MotorSetpoint& wire = command.setpoints._buffer[i];
    const std::string name = std::string(dds::text_of(wire.motor));
    const auto ref = find_motor(name);
    if (!ref) {
      ++refused_setpoints_;
      limited_event(EventKind::rejected_command, "", name,
                    fmt::format("command from client '{}': unknown motor '{}'; the daemon has: {}", client, name,
                                known_motors()));
      continue;
    }
    const auto checked = check_setpoint(wire, command.sequence_number);
    if (!checked.ok()) {
      ++refused_setpoints_;
      limited_event(EventKind::rejected_command, bus_settings(ref->bus).name, name,
                    fmt::format("command from client '{}' for {}: {}", client, name, checked.error()));
      continue;
    }
    // The bus thread drops it too (counted); here the client is told why.
    if (bus_settings(ref->bus).motors[ref->motor].protocol == protocol::Protocol::mit &&
        checked.value().mode == core::ControlMode::current) {
      ++refused_setpoints_;
      limited_event(EventKind::rejected_command, bus_settings(ref->bus).name, name,
                    fmt::format("command from client '{}' for {}: current mode: {} speaks the MIT protocol, which "
                                "has none; send mit, position or velocity setpoints",
                                client, name, name));
      continue;
    }
    inboxes_[ref->bus].post(ref->motor, checked.value());
    ++setpoints_;
  }
}

void Intake::audit(const msg::Request& r, const std::optional<PublicationInfo>& info,
                   const std::optional<RequestSender>& sender) {
  if (!audited(r.op)) {
    return;
  }
  const auto admin = wire::admin_op(r.op);
  const std::string op = r.op == wire::kOpEstop          ? "estop"
                         : r.op == wire::kOpEstopRelease ? "estop release"
                                                         : std::string(core::admin_op_name(*admin));
  const std::string_view motor = text_of(r.motor);
  std::string what = fmt::format("{} {}", op, motor.empty() ? "(all)" : motor);
  if (admin == core::AdminOp::write_param) {
    const std::string name = std::string(dds::text_of(r.param_name));
    what += fmt::format(" {}={}{}", name.empty() ? fmt::format("0x{:04X}", r.param) : name, r.value,
                        r.store ? " (store)" : "");
  } else if (admin == core::AdminOp::zero && r.store) {
    what += " (store)";
  } else if (admin == core::AdminOp::set_id) {
    what += fmt::format(" to id {}", r.new_id);
  } else if (admin == core::AdminOp::set_protocol) {
    what += r.protocol == robstride_msgs_msg_dds__Request_Constants_PROTOCOL_MIT ? " to mit" : " to private";
  }
  const std::string identity =
      sender ? fmt::format("identity {} ({}), ", sender->identity, role_name(sender->role)) : std::string();
  event(
      "", std::string(motor), EventKind::audit,
      fmt::format("{} asked by client '{}' ({}writer {}, participant {})", what, std::string(dds::text_of(r.client_id)),
                  identity, info ? info->guid : "unknown", info ? info->participant_guid : "unknown"),
      IntakeNote::Log::audit);
}

std::optional<RequestSender> Intake::sender_of(const std::optional<PublicationInfo>& info, std::string& refusal) const {
  if (!info) {
    refusal = "its writer is no longer known to the daemon (it left); send it again";
    return std::nullopt;
  }
  auto sender = info->partitions.size() == 1 ? parse_request_partition(info->partitions.front()) : std::nullopt;
  if (!sender) {
    refusal = fmt::format(
        "its writer (participant {}) is in partition(s) '{}', not in exactly one role partition "
        "robstride.ROLE.IDENTITY; write requests as robstridectl --identity does",
        info->participant_guid, fmt::join(info->partitions, "', '"));
  }
  return sender;
}

std::string Intake::pending_limit(dds_instance_handle_t writer, std::int64_t now_ns) {
  std::erase_if(pending_, [this, now_ns](const auto& entry) {
    const bool expired = now_ns - entry.second.asked_ns > kPendingExpiryNs;
    if (expired && entry.second.scheduled) {
      scheduler_.finished(entry.second.bus);  // its result never came: the room is not lost with it
    }
    return expired;
  });
  const auto mine = static_cast<std::size_t>(std::count_if(
      pending_.begin(), pending_.end(), [writer](const auto& entry) { return entry.second.writer == writer; }));
  if (mine >= kOutstandingPerWriter) {
    return fmt::format("this client already has {} requests waiting for a reply (the limit per writer); wait for them",
                       mine);
  }
  if (pending_.size() >= kMaxPending) {
    return fmt::format("the daemon has {} requests waiting for a reply (its limit); try again", pending_.size());
  }
  return {};
}

void Intake::handle_request(const msg::Request& r, dds_instance_handle_t writer) {
  ++requests_;
  const std::string client = std::string(dds::text_of(r.client_id));
  const std::string motor = std::string(dds::text_of(r.motor));
  const auto rejected = [&](const std::string& why) {
    ++refused_requests_;
    reply(client, r.request_id, wire::to_wire(core::AdminStatus::rejected), why);
  };
  const auto writer_info = request_reader_.publication(writer);
  std::optional<RequestSender> sender;
  if (secured_) {
    std::string refusal;
    sender = sender_of(writer_info, refusal);
    if (sender) {
      refusal = request_refusal(sender->role, r.op, r.store);
    }
    if (!refusal.empty()) {
      limited_event(EventKind::refused_request, "", motor,
                    fmt::format("request from client '{}' refused: {}", client, refusal));
      rejected(fmt::format("refused: {}", refusal));
      return;
    }
  }
  audit(r, writer_info, sender);
  if (r.op == wire::kOpEstop || r.op == wire::kOpEstopRelease) {
    const bool on = r.op == wire::kOpEstop;
    for (core::BusInbox& inbox : inboxes_) {
      inbox.request_estop(on);
    }
    const std::string what = on ? fmt::format("e-stop set by client '{}' on {} bus(es)", client, inboxes_.size())
                                : fmt::format("e-stop released by client '{}'", client);
    event("", "", EventKind::estop, what, IntakeNote::Log::none);
    reply(client, r.request_id, wire::to_wire(core::AdminStatus::ok), what);
    return;
  }
  const auto op = wire::admin_op(r.op);
  if (!op) {
    rejected(fmt::format("unknown op {}; see idl/robstride_msgs.idl for the list", r.op));
    return;
  }
  core::AdminRequest request;
  std::size_t bus = 0;
  if (const std::string refusal = build_request(r, *op, request, bus); !refusal.empty()) {
    rejected(refusal);
    return;
  }
  queue_request(r, request, bus, writer);
}

std::string Intake::build_request(const msg::Request& r, core::AdminOp op, core::AdminRequest& request,
                                  std::size_t& bus) const {
  request.op = op;
  if (op == core::AdminOp::scan) {
    const std::string bus_name = std::string(dds::text_of(r.bus));
    const auto found = std::find_if(inboxes_.begin(), inboxes_.end(),
                                    [&bus_name](const core::BusInbox& i) { return i.settings().name == bus_name; });
    if (found == inboxes_.end()) {
      return fmt::format("scan: unknown bus '{}'", bus_name);
    }
    bus = static_cast<std::size_t>(found - inboxes_.begin());
    request.scan_first = r.scan_first;
    request.scan_last = r.scan_last;
    request.host_id_count = static_cast<std::uint8_t>(std::min<std::size_t>(r.host_ids._length, 8));
    for (std::size_t k = 0; k < request.host_id_count; ++k) {
      request.host_ids[k] = r.host_ids._buffer[k];
    }
    if (request.host_id_count == 0) {
      request.host_ids[0] = bus_settings(bus).host_id;
      request.host_id_count = 1;
    }
    const auto protocols = wire::scan_protocols(r.scan_protocols);
    if (!protocols) {
      return fmt::format("scan: scan_protocols {} is not 0 (both), 1 (private only) or 2 (MIT only)", r.scan_protocols);
    }
    request.scan_protocols = *protocols;
  } else {
    const std::string motor = std::string(dds::text_of(r.motor));
    const auto ref = find_motor(motor);
    if (!ref) {
      return fmt::format("{}: unknown motor '{}'; the daemon has: {}", core::admin_op_name(op), motor, known_motors());
    }
    bus = ref->bus;
    request.motor = static_cast<std::uint8_t>(ref->motor);
  }
  request.param = r.param;
  const std::string param_name = std::string(dds::text_of(r.param_name));
  if (request.param == 0 && !param_name.empty()) {
    const protocol::ParamInfo* info = protocol::find_parameter(std::string_view(param_name));
    if (info == nullptr) {
      return fmt::format("{}: unknown parameter '{}' (robstridectl param list shows them)", core::admin_op_name(op),
                         param_name);
    }
    request.param = info->index;
  }
  request.value = r.value;
  request.verify = r.verify;
  request.store = r.store;
  request.new_id = r.new_id;
  if (op == core::AdminOp::set_mode) {
    const auto mode = wire::control_mode(r.mode);
    if (!mode) {
      return fmt::format("set-mode: mode {} is not 0..5 (mit, position, velocity, current, damp, hold)", r.mode);
    }
    request.mode = *mode;
  }
  if (op == core::AdminOp::set_protocol) {
    const auto protocol = wire::motor_protocol(r.protocol);
    if (!protocol) {
      return fmt::format("set-protocol: protocol {} is not 0 (private) or 2 (mit)", r.protocol);
    }
    request.protocol = *protocol;
  }
  return {};
}

void Intake::queue_request(const msg::Request& r, core::AdminRequest request, std::size_t bus,
                           dds_instance_handle_t writer) {
  const std::string client = std::string(dds::text_of(r.client_id));
  const std::int64_t now = MonotonicClock().now_ns();
  const bool urgent = core::AdminQueues::is_urgent(request.op);
  // A stop is never held back by the request limits: its own queue on the bus bounds it.
  if (const std::string limit = urgent ? std::string() : pending_limit(writer, now); !limit.empty()) {
    ++refused_requests_;
    reply(client, r.request_id, wire::kStatusBusy, fmt::format("busy: {}", limit));
    return;
  }
  request.tag = next_tag_++;
  // Its place is where it arrived: the fair queue below may submit it after a later stop.
  request.order = inboxes_[bus].reserve_order();
  pending_[request.tag] = Pending{request, client, r.request_id, writer, now, bus, !urgent};
  // Before the bus can see it: the publisher must know whom to answer when its result comes.
  IntakeNote note;
  note.kind = IntakeNote::Kind::awaiting;
  note.client_id = client;
  note.request_id = r.request_id;
  note.tag = request.tag;
  note.request = request;
  notes_.send(std::move(note));
  if (!urgent) {
    scheduler_.enqueue(RequestScheduler::Item{writer, bus, request.tag});
    return;  // dispatch() hands it on, in its turn
  }
  if (!inboxes_[bus].submit(request)) {
    pending_.erase(request.tag);
    ++refused_requests_;
    reply(client, r.request_id, wire::kStatusBusy,
          fmt::format("busy: bus {} has {} stops waiting (its limit); try again", bus_settings(bus).name,
                      core::AdminQueues::kUrgentCapacity),
          request.tag);
  }
}

void Intake::dispatch() {
  while (const auto item = scheduler_.next()) {
    const auto it = pending_.find(item->tag);
    if (it == pending_.end()) {
      scheduler_.finished(item->bus);  // forgotten meanwhile
      continue;
    }
    if (inboxes_[item->bus].submit(it->second.request)) {
      continue;
    }
    scheduler_.finished(item->bus);
    ++refused_requests_;
    reply(it->second.client_id, it->second.request_id, wire::kStatusBusy,
          fmt::format("busy: bus {} has {} requests waiting (its queue's limit); try again",
                      bus_settings(item->bus).name, core::AdminQueues::kRequestCapacity),
          it->first);
    pending_.erase(it);
  }
}

}  // namespace robstride::dds
