#include "robstride/dds/bridge.hpp"

#include <fmt/format.h>
#include <poll.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>

#include "robstride/clock/clock.hpp"
#include "robstride/clock/rate_limiter.hpp"
#include "robstride/clock/thread_name.hpp"
#include "robstride/core/wake_signal.hpp"
#include "robstride/dds/access_policy.hpp"
#include "robstride/dds/command_check.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/request_scheduler.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/dds/writer_sequences.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::dds {

namespace {

std::string event_kind(const core::MotorEvent& e) {
  switch (e.reason) {
    case core::Reason::mode_switched:
    case core::Reason::mode_switch_failed:
      return "mode_switch";
    case core::Reason::position_limit:
    case core::Reason::inside_limits:
      return "position_limit";
    case core::Reason::implausible_feedback:
      return "implausible_feedback";
    case core::Reason::param_drift:
      return "param_drift";
    case core::Reason::duplicate_id:
      return "duplicate_id";
    default:
      break;
  }
  if (e.from == core::Lifecycle::offline) {
    return "online";
  }
  switch (e.to) {
    case core::Lifecycle::fault:
      return "fault";
    case core::Lifecycle::timeout:
      return "timeout";
    case core::Lifecycle::offline:
      return "offline";
    case core::Lifecycle::estop:
      return "estop";
    case core::Lifecycle::enabled:
      return "enabled";
    case core::Lifecycle::disabled:
      return "disabled";
    default:
      return "state";
  }
}

struct MotorRef {
  std::size_t bus = 0;
  std::size_t motor = 0;
};

struct Pending {
  std::string client_id;
  std::uint64_t request_id = 0;
  core::AdminRequest request;
  dds_instance_handle_t writer = 0;
  std::int64_t asked_ns = 0;
  std::size_t bus = 0;
  bool scheduled = false;  // went through the scheduler (not a disable or clear-fault), so its end makes room
};

// Requests one writer may have waiting for a reply; more are answered busy, so that one
// client flooding the request topic leaves room in the buses' queues for the others.
constexpr std::size_t kOutstandingPerWriter = 4;
// Requests waiting for a reply across all writers; also the bound of the table.
constexpr std::size_t kMaxPending = 256;
// A request whose result never came (a result queue overflowed) is forgotten after this:
// longer than the longest operation (a scan of every id, 120 s).
constexpr std::int64_t kPendingExpiryNs = 150'000'000'000;
// How often the reader thread forgets the sequences of writers that went away.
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
    case core::AdminOp::clear_fault:
      return true;
    default:
      return false;
  }
}

Qos announced(void (*profile)(Qos&), const std::string& announcement) {
  Qos q = Qos::with(profile);
  q.user_data(announcement);
  return q;
}

Qos request_reader_qos(bool secured) {
  Qos q = Qos::with(qos::request);
  if (secured) {
    q.partition(kRequestPartitions);
  }
  return q;
}

Qos state_writer_qos(double state_rate_hz, const std::string& announcement) {
  Qos q = announced(qos::state, announcement);
  q.deadline(qos::state_deadline(state_rate_hz));
  return q;
}

}  // namespace

struct Bridge::Impl {
  Impl(const BridgeSettings& s, std::vector<core::BusLoop*> loops, BusObserver* obs);

  void read_loop();
  void publish_loop();
  // Events, results and parameters of every bus; the state of each bus whose cycle completed
  // (at most state_rate_hz), or that has been quiet for half the state deadline; `flush`: every one.
  void publish_once(bool diagnostics_due, std::int64_t now_ns, bool flush);
  // Waits until a bus completes a cycle, a capped or quiet bus's state is due, diagnostics are due
  // (`next_diagnostics_ns`) or stop() is called.
  void wait_for_publishing(std::int64_t next_diagnostics_ns, std::vector<pollfd>& fds);
  void handle_command(const msg::Command& command, dds_instance_handle_t writer);
  void handle_request(const msg::Request& request, dds_instance_handle_t writer);
  void audit(const msg::Request& request, const std::optional<PublicationInfo>& info,
             const std::optional<RequestSender>& sender);
  // With DDS Security on: the request's sender as its writer's partition names it, or why it is refused.
  std::optional<RequestSender> sender_of(const std::optional<PublicationInfo>& info, std::string& refusal) const;
  void prune_writers();
  // The reason a request from `writer` cannot be queued now, or empty.
  std::string pending_limit(dds_instance_handle_t writer, std::int64_t now_ns);
  void reply(const std::string& client_id, std::uint64_t request_id, std::uint8_t status, const std::string& message);
  void reply_result(std::size_t bus, const Pending& pending, const core::AdminResult& result);
  void refuse(const std::string& bus, const std::string& motor, const std::string& what);
  // An event at most 20 a second (burst 50) across the reader thread's kinds, and logged.
  void limited_event(const std::string& kind, const std::string& bus, const std::string& motor,
                     const std::string& what);
  void publish_event(const std::string& bus, const std::string& motor, const std::string& kind,
                     const std::string& message);
  void publish_state(std::size_t bus, const core::BusSnapshot& snapshot);
  void publish_diagnostics(std::size_t bus, const core::BusSnapshot& snapshot);
  void publish_parameters();
  void learn_parameters(std::size_t bus, const core::AdminResult& result, const Pending* pending);
  std::optional<MotorRef> find_motor(const std::string& name) const;
  [[nodiscard]] std::string known_motors() const {
    std::vector<std::string> motor_names;
    for (const core::BusLoop* loop : buses) {
      for (const auto& m : loop->settings().motors) {
        motor_names.push_back(m.name);
      }
    }
    return fmt::format("{}", fmt::join(motor_names, ", "));
  }
  [[nodiscard]] std::string motor_name(std::size_t bus, std::size_t motor) const {
    return buses[bus]->settings().motors[motor].name;
  }

  BridgeSettings settings;
  std::vector<core::BusLoop*> buses;      // for their settings: names and ids, which never change
  std::vector<core::BusInbox> inboxes;    // the reader thread's
  std::vector<core::BusOutbox> outboxes;  // the publisher thread's
  BusObserver* observer;
  TopicNames names;
  std::string announcement;
  Participant participant;
  Topic state_topic, command_topic, request_topic, reply_topic, parameters_topic, diagnostics_topic, events_topic;
  Writer<msg::BusState> state_writer;
  Reader<msg::Command> command_reader;
  Reader<msg::Request> request_reader;
  Writer<msg::Reply> reply_writer;
  Writer<msg::Parameters> parameters_writer;
  Writer<msg::BusDiagnostics> diagnostics_writer;
  Writer<msg::Event> events_writer;
  GuardCondition wake;
  ReadCondition commands_ready;
  ReadCondition requests_ready;
  WaitSet waitset;

  std::atomic<bool> stopping{false};
  std::thread reader_thread;
  std::thread publisher_thread;

  // Reader thread only.
  WriterSequences command_sequences;
  std::int64_t next_writer_prune_ns = 0;
  RateLimiter refusal_limiter{20.0, 50.0};
  std::mutex events_mutex;  // both threads publish events and replies

  // Shared by the reader (inserts) and the publisher (takes); neither is real-time.
  std::mutex own_mutex;
  std::vector<std::pair<std::size_t, core::AdminRequest>> own_requests;
  void submit_own_requests();
  std::mutex pending_mutex;  // guards pending and scheduler
  std::unordered_map<std::uint64_t, Pending> pending;
  RequestScheduler scheduler;
  // Reader thread: hands the scheduler's next requests to their buses.
  void dispatch();
  std::uint64_t next_tag = 1;

  // Publisher thread only.
  std::vector<std::uint64_t> state_sequence;
  std::vector<std::int64_t> last_state_ns;  // per bus
  std::vector<bool> cycle_pending;          // per bus: a completed cycle not yet published
  // state_rate_hz as a cap: a token bucket per bus, in ns of credit, one sample costing
  // state_cap_ns (1 / state_rate_hz), holding two so that a cycle a little early is not
  // pushed to a grid of the publisher's own.
  std::vector<std::int64_t> state_credit_ns;
  std::vector<std::int64_t> credit_time_ns;
  std::int64_t state_cap_ns = 0;
  std::int64_t state_quiet_ns = 0;  // half the state deadline: published then even without a cycle
  core::WakeSignal publisher_stop;
  std::vector<std::vector<std::map<std::uint16_t, double>>> known_parameters;
  bool parameters_dirty = true;

  std::atomic<std::uint64_t> commands{0}, setpoints{0}, refused_setpoints{0}, requests{0}, refused_requests{0},
      replies{0}, state_samples{0}, write_failures{0};
};

Bridge::Impl::Impl(const BridgeSettings& s, std::vector<core::BusLoop*> loops, BusObserver* obs)
    : settings(s),
      buses(std::move(loops)),
      observer(obs),
      names(s.topic_prefix),
      announcement(daemon_announcement(s.topic_prefix, static_cast<long>(getpid()))),
      participant(static_cast<dds_domainid_t>(s.domain), s.security ? &*s.security : nullptr),
      state_topic(participant, robstride_msgs_msg_dds__BusState__desc, names.state, Qos()),
      command_topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, Qos()),
      request_topic(participant, robstride_msgs_msg_dds__Request__desc, names.request, Qos()),
      reply_topic(participant, robstride_msgs_msg_dds__Reply__desc, names.reply, Qos()),
      parameters_topic(participant, robstride_msgs_msg_dds__Parameters__desc, names.parameters, Qos()),
      diagnostics_topic(participant, robstride_msgs_msg_dds__BusDiagnostics__desc, names.diagnostics, Qos()),
      events_topic(participant, robstride_msgs_msg_dds__Event__desc, names.events, Qos()),
      state_writer(participant, state_topic, state_writer_qos(s.state_rate_hz, announcement)),
      command_reader(participant, command_topic, Qos::with(qos::command_reader)),
      request_reader(participant, request_topic, request_reader_qos(s.security.has_value())),
      reply_writer(participant, reply_topic, announced(qos::reply, announcement)),
      parameters_writer(participant, parameters_topic, announced(qos::parameters, announcement)),
      diagnostics_writer(participant, diagnostics_topic, announced(qos::diagnostics, announcement)),
      events_writer(participant, events_topic, announced(qos::events, announcement)),
      wake(participant),
      commands_ready(command_reader),
      requests_ready(request_reader),
      waitset(participant),
      scheduler(buses.size()),
      state_sequence(buses.size(), 0),
      last_state_ns(buses.size(), 0),
      cycle_pending(buses.size(), false),
      state_credit_ns(buses.size(), 2 * static_cast<std::int64_t>(1e9 / s.state_rate_hz)),
      credit_time_ns(buses.size(), 0),
      state_cap_ns(static_cast<std::int64_t>(1e9 / s.state_rate_hz)),
      state_quiet_ns(qos::state_deadline(s.state_rate_hz) / 2) {
  waitset.attach(wake);
  waitset.attach(commands_ready);
  waitset.attach(requests_ready);
  for (core::BusLoop* loop : buses) {
    known_parameters.emplace_back(loop->motor_count());
    inboxes.push_back(loop->take_inbox());
    outboxes.push_back(loop->take_outbox());
  }
}

std::optional<MotorRef> Bridge::Impl::find_motor(const std::string& name) const {
  const auto colon = name.find(':');
  for (std::size_t b = 0; b < buses.size(); ++b) {
    const core::BusSettings& bus = buses[b]->settings();
    for (std::size_t m = 0; m < bus.motors.size(); ++m) {
      const bool by_name = bus.motors[m].name == name;
      const bool by_bus_id = colon != std::string::npos && name.substr(0, colon) == bus.name &&
                             name.substr(colon + 1) == std::to_string(bus.motors[m].id);
      if (by_name || by_bus_id) {
        return MotorRef{b, m};
      }
    }
  }
  return std::nullopt;
}

void Bridge::Impl::read_loop() {
  while (!stopping.load(std::memory_order_acquire)) {
    waitset.wait(DDS_MSECS(100));
    wake.reset();
    command_reader.take_with_writer([this](const msg::Command& c, dds_instance_handle_t w) { handle_command(c, w); });
    request_reader.take_with_writer([this](const msg::Request& r, dds_instance_handle_t w) { handle_request(r, w); });
    dispatch();
    submit_own_requests();
    prune_writers();
  }
}

void Bridge::Impl::submit_own_requests() {
  std::vector<std::pair<std::size_t, core::AdminRequest>> taken;
  {
    const std::lock_guard lock(own_mutex);
    taken.swap(own_requests);
  }
  for (const auto& [bus, request] : taken) {
    if (!inboxes[bus].submit(request) && observer != nullptr) {
      observer->on_refused(fmt::format("{} for {}: the bus's request queue is full; send SIGHUP again",
                                       core::admin_op_name(request.op), motor_name(bus, request.motor)));
    }
  }
}

void Bridge::Impl::refuse(const std::string& bus, const std::string& motor, const std::string& what) {
  limited_event("rejected_command", bus, motor, what);
}

void Bridge::Impl::limited_event(const std::string& kind, const std::string& bus, const std::string& motor,
                                 const std::string& what) {
  std::uint64_t held_back = 0;
  if (!refusal_limiter.allow(MonotonicClock().now_ns(), held_back)) {
    return;  // counted in the stats; the next one that passes says how many were held back
  }
  const std::string message = held_back > 0 ? fmt::format("{} [{} more held back]", what, held_back) : what;
  publish_event(bus, motor, kind, message);
  if (observer != nullptr) {
    observer->on_refused(message);
  }
}

void Bridge::Impl::prune_writers() {
  const std::int64_t now = MonotonicClock().now_ns();
  if (now < next_writer_prune_ns) {
    return;
  }
  next_writer_prune_ns = now + kWriterPruneNs;
  const std::vector<dds_instance_handle_t> present = command_reader.publications();
  command_sequences.keep_only(present);
}

void Bridge::Impl::handle_command(const msg::Command& command, dds_instance_handle_t writer) {
  ++commands;
  const std::string client = std::string(dds::text_of(command.client_id));
  const WriterSequences::Seen seen = command_sequences.note(writer, command.sequence_number, MonotonicClock().now_ns());
  if (seen.restarted) {
    // One writer's samples arrive in order: its count went back, so it restarted it. Never a lock-out.
    limited_event("sequence_restart", "", "",
                  fmt::format("command from client '{}': sequence restarted at {} (was {}); taken as a new count",
                              client, command.sequence_number, seen.previous));
  }
  for (std::uint32_t i = 0; i < command.setpoints._length; ++i) {
    const msg::MotorSetpoint& wire = command.setpoints._buffer[i];
    const std::string name = std::string(dds::text_of(wire.motor));
    const auto ref = find_motor(name);
    if (!ref) {
      ++refused_setpoints;
      refuse("", name,
             fmt::format("command from client '{}': unknown motor '{}'; the daemon has: {}", client, name,
                         known_motors()));
      continue;
    }
    const auto checked = check_setpoint(wire, command.sequence_number);
    if (!checked.ok()) {
      ++refused_setpoints;
      refuse(buses[ref->bus]->settings().name, name,
             fmt::format("command from client '{}' for {}: {}", client, name, checked.error()));
      continue;
    }
    inboxes[ref->bus].post(ref->motor, checked.value());
    ++setpoints;
  }
}

void Bridge::Impl::reply(const std::string& client_id, std::uint64_t request_id, std::uint8_t status,
                         const std::string& message) {
  msg::Reply out{};
  set_text(out.client_id, client_id);
  out.request_id = request_id;
  out.status = status;
  set_text(out.message, message);
  const std::lock_guard lock(events_mutex);
  if (!reply_writer.write(out)) {
    ++write_failures;
  }
  ++replies;
}

void Bridge::Impl::audit(const msg::Request& r, const std::optional<PublicationInfo>& info,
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
  }
  const std::string identity =
      sender ? fmt::format("identity {} ({}), ", sender->identity, role_name(sender->role)) : std::string();
  const std::string message =
      fmt::format("{} asked by client '{}' ({}writer {}, participant {})", what, std::string(dds::text_of(r.client_id)),
                  identity, info ? info->guid : "unknown", info ? info->participant_guid : "unknown");
  publish_event("", std::string(dds::text_of(r.motor)), "audit", message);
  if (observer != nullptr) {
    observer->on_audit(message);
  }
}

std::optional<RequestSender> Bridge::Impl::sender_of(const std::optional<PublicationInfo>& info,
                                                     std::string& refusal) const {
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

std::string Bridge::Impl::pending_limit(dds_instance_handle_t writer, std::int64_t now_ns) {
  const std::lock_guard lock(pending_mutex);
  std::erase_if(pending, [this, now_ns](const auto& entry) {
    const bool expired = now_ns - entry.second.asked_ns > kPendingExpiryNs;
    if (expired && entry.second.scheduled) {
      scheduler.finished(entry.second.bus);  // its result never came: the room is not lost with it
    }
    return expired;
  });
  const auto mine = static_cast<std::size_t>(std::count_if(
      pending.begin(), pending.end(), [writer](const auto& entry) { return entry.second.writer == writer; }));
  if (mine >= kOutstandingPerWriter) {
    return fmt::format("this client already has {} requests waiting for a reply (the limit per writer); wait for them",
                       mine);
  }
  if (pending.size() >= kMaxPending) {
    return fmt::format("the daemon has {} requests waiting for a reply (its limit); try again", pending.size());
  }
  return {};
}

void Bridge::Impl::handle_request(const msg::Request& r, dds_instance_handle_t writer) {
  ++requests;
  const std::string client = std::string(dds::text_of(r.client_id));
  const std::string motor = std::string(dds::text_of(r.motor));
  const auto rejected = [&](const std::string& why) {
    ++refused_requests;
    reply(client, r.request_id, wire::to_wire(core::AdminStatus::rejected), why);
  };
  const auto writer_info = request_reader.publication(writer);
  std::optional<RequestSender> sender;
  if (settings.security) {
    std::string refusal;
    sender = sender_of(writer_info, refusal);
    if (sender) {
      refusal = request_refusal(sender->role, r.op, r.store);
    }
    if (!refusal.empty()) {
      limited_event("refused_request", "", motor, fmt::format("request from client '{}' refused: {}", client, refusal));
      rejected(fmt::format("refused: {}", refusal));
      return;
    }
  }
  audit(r, writer_info, sender);
  if (r.op == wire::kOpEstop || r.op == wire::kOpEstopRelease) {
    const bool on = r.op == wire::kOpEstop;
    for (core::BusInbox& inbox : inboxes) {
      inbox.request_estop(on);
    }
    const std::string what = on ? fmt::format("e-stop set by client '{}' on {} bus(es)", client, buses.size())
                                : fmt::format("e-stop released by client '{}'", client);
    publish_event("", "", "estop", what);
    reply(client, r.request_id, wire::to_wire(core::AdminStatus::ok), what);
    return;
  }
  const auto op = wire::admin_op(r.op);
  if (!op) {
    rejected(fmt::format("unknown op {}; see idl/robstride_msgs.idl for the list", r.op));
    return;
  }
  core::AdminRequest request;
  request.op = *op;
  std::size_t bus = 0;
  if (*op == core::AdminOp::scan) {
    const std::string bus_name = std::string(dds::text_of(r.bus));
    bool found = false;
    for (std::size_t b = 0; b < buses.size(); ++b) {
      found = found || buses[b]->settings().name == bus_name;
      bus = buses[b]->settings().name == bus_name ? b : bus;
    }
    if (!found) {
      rejected(fmt::format("scan: unknown bus '{}'", bus_name));
      return;
    }
    request.scan_first = r.scan_first;
    request.scan_last = r.scan_last;
    request.host_id_count = static_cast<std::uint8_t>(std::min<std::size_t>(r.host_ids._length, 8));
    for (std::size_t k = 0; k < request.host_id_count; ++k) {
      request.host_ids[k] = r.host_ids._buffer[k];
    }
    if (request.host_id_count == 0) {
      request.host_ids[0] = buses[bus]->settings().host_id;
      request.host_id_count = 1;
    }
  } else {
    const auto ref = find_motor(motor);
    if (!ref) {
      rejected(
          fmt::format("{}: unknown motor '{}'; the daemon has: {}", core::admin_op_name(*op), motor, known_motors()));
      return;
    }
    bus = ref->bus;
    request.motor = static_cast<std::uint8_t>(ref->motor);
  }
  request.param = r.param;
  const std::string param_name = std::string(dds::text_of(r.param_name));
  if (request.param == 0 && !param_name.empty()) {
    const protocol::ParamInfo* info = protocol::find_parameter(std::string_view(param_name));
    if (info == nullptr) {
      rejected(fmt::format("{}: unknown parameter '{}' (robstridectl param list shows them)", core::admin_op_name(*op),
                           param_name));
      return;
    }
    request.param = info->index;
  }
  request.value = r.value;
  request.verify = r.verify;
  request.store = r.store;
  request.new_id = r.new_id;
  if (*op == core::AdminOp::set_mode) {
    const auto mode = wire::control_mode(r.mode);
    if (!mode) {
      rejected(fmt::format("set-mode: mode {} is not 0..5 (mit, position, velocity, current, damp, hold)", r.mode));
      return;
    }
    request.mode = *mode;
  }
  const std::int64_t now = MonotonicClock().now_ns();
  const bool urgent = core::AdminEngine::is_urgent(request.op);
  // A stop is never held back by the request limits: its own queue on the bus bounds it.
  if (const std::string limit = urgent ? std::string() : pending_limit(writer, now); !limit.empty()) {
    ++refused_requests;
    reply(client, r.request_id, wire::kStatusBusy, fmt::format("busy: {}", limit));
    return;
  }
  {
    const std::lock_guard lock(pending_mutex);
    request.tag = next_tag++;
    pending[request.tag] = Pending{client, r.request_id, request, writer, now, bus, !urgent};
    if (!urgent) {
      scheduler.enqueue(RequestScheduler::Item{writer, bus, request.tag});
      return;  // dispatch() hands it on, in its turn
    }
  }
  if (!inboxes[bus].submit(request)) {
    {
      const std::lock_guard lock(pending_mutex);
      pending.erase(request.tag);
    }
    ++refused_requests;
    reply(client, r.request_id, wire::kStatusBusy,
          fmt::format("busy: bus {} has {} stops waiting (its limit); try again", buses[bus]->settings().name,
                      core::AdminEngine::kUrgentCapacity));
  }
}

void Bridge::Impl::dispatch() {
  while (true) {
    Pending refused;
    {
      const std::lock_guard lock(pending_mutex);
      const auto item = scheduler.next();
      if (!item) {
        return;
      }
      const auto it = pending.find(item->tag);
      if (it == pending.end()) {
        scheduler.finished(item->bus);  // forgotten meanwhile
        continue;
      }
      if (inboxes[item->bus].submit(it->second.request)) {
        continue;
      }
      scheduler.finished(item->bus);
      refused = it->second;
      pending.erase(it);
    }
    ++refused_requests;
    reply(refused.client_id, refused.request_id, wire::kStatusBusy,
          fmt::format("busy: bus {} has {} requests waiting (its queue's limit); try again",
                      buses[refused.bus]->settings().name, core::AdminEngine::kRequestCapacity));
  }
}

void Bridge::Impl::reply_result(std::size_t bus, const Pending& p, const core::AdminResult& r) {
  const std::string name = r.op == core::AdminOp::scan ? buses[bus]->settings().name : motor_name(bus, r.motor);
  const std::string message = core::describe(r, name);
  std::vector<msg::FoundMotor> found(r.found_count);
  for (std::size_t k = 0; k < found.size(); ++k) {
    found[k].id = r.found[k].id;
    found[k].host_id = r.found[k].host_id;
    std::copy(r.found[k].uid.begin(), r.found[k].uid.end(), std::begin(found[k].uid));
  }
  msg::Reply out{};
  set_text(out.client_id, p.client_id);
  out.request_id = p.request_id;
  out.status = wire::to_wire(r.status);
  set_text(out.message, message);
  out.param = r.param;
  out.value = r.value;
  out.expected = r.expected;
  std::copy(r.version.parts.begin(), r.version.parts.end(), std::begin(out.version));
  out.probed = r.probed;
  out.to_probe = r.to_probe;
  point_at(out.found, found);
  const std::lock_guard lock(events_mutex);
  if (!reply_writer.write(out)) {
    ++write_failures;
  }
  ++replies;
}

void Bridge::Impl::publish_event(const std::string& bus, const std::string& motor, const std::string& kind,
                                 const std::string& message) {
  msg::Event out{};
  set_text(out.bus, bus);
  set_text(out.motor, motor);
  set_text(out.kind, kind);
  set_text(out.message, message);
  out.wall_ns = wall_clock_ns();
  const std::lock_guard lock(events_mutex);
  if (!events_writer.write(out)) {
    ++write_failures;
  }
}

void Bridge::Impl::learn_parameters(std::size_t bus, const core::AdminResult& r, const Pending* p) {
  if (r.status != core::AdminStatus::ok || r.motor >= known_parameters[bus].size()) {
    return;
  }
  auto& known = known_parameters[bus][r.motor];
  switch (r.op) {
    case core::AdminOp::read_param:
      known[r.param] = r.value;
      break;
    case core::AdminOp::write_param:
      known[r.param] = p != nullptr ? p->request.value : r.value;
      break;
    case core::AdminOp::zero:
      known[protocol::param_index::zero_sta] = 1;
      break;
    case core::AdminOp::configure: {
      const core::MotorSettings& m = buses[bus]->settings().motors[r.motor];
      known[protocol::param_index::can_timeout] = protocol::can_timeout_ticks(m.motor_can_timeout_ms);
      known[protocol::param_index::run_mode] = core::run_mode_of(m.mode);
      for (const auto& [param_name, value] : m.params) {
        if (const protocol::ParamInfo* info = protocol::find_parameter(std::string_view(param_name))) {
          known[info->index] = value;
        }
      }
      break;
    }
    default:
      return;
  }
  parameters_dirty = true;
}

void Bridge::Impl::publish_parameters() {
  std::vector<std::vector<msg::ParameterValue>> values;
  std::vector<msg::MotorParameters> motors;
  for (const auto& bus_parameters : known_parameters) {
    for (const auto& motor_parameters : bus_parameters) {
      auto& list = values.emplace_back();
      for (const auto& [index, value] : motor_parameters) {
        const protocol::ParamInfo* info = protocol::find_parameter(index);
        msg::ParameterValue v{};
        v.index = index;
        set_text(v.name, info != nullptr ? info->name : std::string_view());
        v.value = value;
        list.push_back(v);
      }
    }
  }
  std::size_t k = 0;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    for (std::size_t m = 0; m < known_parameters[b].size(); ++m, ++k) {
      msg::MotorParameters mp{};
      set_text(mp.bus, buses[b]->settings().name);
      set_text(mp.motor, buses[b]->settings().motors[m].name);
      point_at(mp.values, values[k]);
      motors.push_back(mp);
    }
  }
  msg::Parameters out{};
  point_at(out.motors, motors);
  if (!parameters_writer.write(out)) {
    ++write_failures;
  }
  parameters_dirty = false;
}

void Bridge::Impl::publish_state(std::size_t bus, const core::BusSnapshot& s) {
  const core::BusSettings& settings_of_bus = buses[bus]->settings();
  std::vector<msg::MotorState> motors(s.count);
  std::int64_t newest_feedback = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const core::MotorStatus& m = s.motors[i];
    msg::MotorState& out = motors[i];
    set_text(out.name, settings_of_bus.motors[i].name);
    out.id = settings_of_bus.motors[i].id;
    out.mode = wire::to_wire(m.mode);
    out.lifecycle = wire::to_wire(m.lifecycle);
    out.run_mode = static_cast<std::int8_t>(m.run_mode);
    out.configured = m.configured;
    out.fault_bits = m.fault_bits;
    out.fault_word = m.fault_word;
    out.warning_word = m.warning_word;
    out.position = m.position;
    out.velocity = m.velocity;
    out.torque = m.torque;
    out.temperature = m.temperature;
    out.feedback_age_ns = m.feedback_ns == 0 ? -1 : s.time_ns - m.feedback_ns;
    out.applied_sequence = m.applied_sequence;
    out.next_slot_ns = s.next_slot_ns[i];
    newest_feedback = std::max(newest_feedback, m.feedback_ns);
  }
  msg::BusState out{};
  set_text(out.bus, settings_of_bus.name);
  out.sequence_number = ++state_sequence[bus];
  out.monotonic_ns = s.time_ns;
  out.wall_ns = wall_clock_ns();
  out.newest_feedback_ns = newest_feedback;
  point_at(out.motors, motors);
  if (!state_writer.write(out)) {
    ++write_failures;
  }
  ++state_samples;
}

void Bridge::Impl::publish_diagnostics(std::size_t bus, const core::BusSnapshot& s) {
  const core::BusSettings& settings_of_bus = buses[bus]->settings();
  std::vector<msg::MotorDiagnostics> motors(s.count);
  for (std::size_t i = 0; i < s.count; ++i) {
    const core::MotorStatus& m = s.motors[i];
    msg::MotorDiagnostics& out = motors[i];
    set_text(out.name, settings_of_bus.motors[i].name);
    out.replies = m.replies;
    out.missed_replies = m.missed_replies;
    out.timeouts = m.timeouts;
    out.clamped_setpoints = m.clamped_setpoints;
    out.rejected_setpoints = m.rejected_setpoints;
    out.mode_switches = m.mode_switches;
    out.feedback_age_ns = m.feedback_ns == 0 ? -1 : s.time_ns - m.feedback_ns;
    out.position_limit_hits = m.position_limit_hits;
    out.implausible_replies = m.implausible_replies;
    out.guard_clamped = m.guard_clamped;
    out.guard_blocked = m.guard_blocked;
    out.param_drifts = m.param_drifts;
    out.duplicate_windows = m.duplicate_windows;
    out.stores = m.stores;
  }
  const std::string state_name(can::bus_state_name(s.stats.bus_state));
  msg::BusDiagnostics out{};
  set_text(out.bus, settings_of_bus.name);
  set_text(out.can_interface, settings_of_bus.interface);
  out.wall_ns = wall_clock_ns();
  out.bus_load = static_cast<float>(s.stats.bus_load);
  out.period_error_min_ns = s.stats.lateness.min_ns;
  out.period_error_avg_ns = s.stats.lateness.avg_ns;
  out.period_error_p99_ns = s.stats.lateness.p99_ns;
  out.period_error_max_ns = s.stats.lateness.max_ns;
  out.overruns = s.stats.overruns;
  out.frames_sent = s.stats.frames_sent;
  out.frames_received = s.stats.frames_received;
  out.frames_dropped = s.stats.send_queue_full;
  out.send_failed = s.stats.send_failed;
  out.error_frames = s.stats.error_frames;
  out.decode_errors = s.stats.decode_errors;
  out.untrusted_frames = s.stats.untrusted_frames;
  set_text(out.bus_state, state_name);
  point_at(out.motors, motors);
  if (!diagnostics_writer.write(out)) {
    ++write_failures;
  }
}

void Bridge::Impl::publish_once(bool diagnostics_due, std::int64_t now_ns, bool flush) {
  for (std::size_t b = 0; b < buses.size(); ++b) {
    core::BusOutbox& loop = outboxes[b];
    const std::string& bus_name = loop.settings().name;
    core::BusEvent event;
    while (loop.take_event(event)) {
      publish_event(bus_name, motor_name(b, event.motor), event_kind(event.event), core::describe(event.event));
      if (observer != nullptr) {
        observer->on_event(b, event);
      }
    }
    can::BusEvent port_event;
    while (loop.take_port_event(port_event)) {
      publish_event(bus_name, "", "bus", std::string(can::bus_event_name(port_event.kind)));
      if (observer != nullptr) {
        observer->on_port_event(b, port_event);
      }
    }
    core::AdminResult result;
    while (loop.take_result(result)) {
      std::optional<Pending> p;
      if (result.tag != 0) {
        const std::lock_guard lock(pending_mutex);
        const auto it = pending.find(result.tag);
        if (it != pending.end()) {
          p = it->second;
          if (result.status != core::AdminStatus::progress) {
            if (it->second.scheduled) {
              scheduler.finished(it->second.bus);
              wake.trigger();  // the reader thread hands on the next request
            }
            pending.erase(it);
          }
        }
      }
      if (p) {
        reply_result(b, *p, result);
      }
      if (result.detail == core::AdminDetail::config_drift) {
        publish_event(bus_name, motor_name(b, result.motor), "config_drift",
                      core::describe(result, motor_name(b, result.motor)));
      }
      learn_parameters(b, result, p ? &*p : nullptr);
      if (observer != nullptr) {
        observer->on_result(b, result);
      }
    }
    state_credit_ns[b] = std::min(2 * state_cap_ns, state_credit_ns[b] + (now_ns - credit_time_ns[b]));
    credit_time_ns[b] = now_ns;
    const bool state_due = flush || (cycle_pending[b] && state_credit_ns[b] >= state_cap_ns) ||
                           now_ns >= last_state_ns[b] + state_quiet_ns;
    // Only a fresh snapshot is published: a stalled bus thread must look stalled to every client.
    if ((state_due || diagnostics_due) && loop.take_snapshot()) {
      const core::BusSnapshot& snapshot = loop.snapshot();
      publish_state(b, snapshot);
      last_state_ns[b] = now_ns;
      state_credit_ns[b] = std::max<std::int64_t>(0, state_credit_ns[b] - state_cap_ns);
      cycle_pending[b] = false;
      if (observer != nullptr) {
        observer->on_snapshot(b, snapshot);
      }
    }
    if (diagnostics_due) {
      publish_diagnostics(b, loop.snapshot());
    }
  }
  if (parameters_dirty) {
    publish_parameters();
  }
}

void Bridge::Impl::wait_for_publishing(std::int64_t next_diagnostics_ns, std::vector<pollfd>& fds) {
  std::int64_t deadline = next_diagnostics_ns;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    const std::int64_t credit_due = credit_time_ns[b] + std::max<std::int64_t>(0, state_cap_ns - state_credit_ns[b]);
    deadline = std::min(deadline, cycle_pending[b] ? credit_due : last_state_ns[b] + state_quiet_ns);
  }
  for (pollfd& fd : fds) {
    fd.revents = 0;
  }
  const std::int64_t left = std::max<std::int64_t>(0, deadline - MonotonicClock().now_ns());
  constexpr std::int64_t kNsPerSecond = 1'000'000'000;
  const timespec timeout{static_cast<time_t>(left / kNsPerSecond), static_cast<long>(left % kNsPerSecond)};
  if (ppoll(fds.data(), fds.size(), &timeout, nullptr) <= 0) {
    return;
  }
  for (std::size_t b = 0; b < buses.size(); ++b) {
    if (fds[b].revents != 0) {
      outboxes[b].cycle_signal().lower();
      cycle_pending[b] = true;
    }
  }
}

void Bridge::Impl::publish_loop() {
  const auto diagnostics_period = static_cast<std::int64_t>(1e9 / settings.diagnostics_rate_hz);
  std::int64_t next_diagnostics = MonotonicClock().now_ns() + diagnostics_period;
  std::vector<pollfd> fds;  // each bus's cycle signal, then the stop signal
  for (const core::BusOutbox& outbox : outboxes) {
    fds.push_back(pollfd{outbox.cycle_signal().fd(), POLLIN, 0});
  }
  fds.push_back(pollfd{publisher_stop.fd(), POLLIN, 0});
  while (!stopping.load(std::memory_order_acquire)) {
    wait_for_publishing(next_diagnostics, fds);
    const std::int64_t now = MonotonicClock().now_ns();
    const bool diagnostics_due = now >= next_diagnostics;
    if (diagnostics_due) {
      next_diagnostics += diagnostics_period * (1 + (now - next_diagnostics) / diagnostics_period);
    }
    publish_once(diagnostics_due, now, false);
  }
  publish_once(true, MonotonicClock().now_ns(), true);
}

Bridge::Bridge(const BridgeSettings& settings, std::vector<core::BusLoop*> buses, BusObserver* observer)
    : impl_(std::make_unique<Impl>(settings, std::move(buses), observer)) {}

Bridge::~Bridge() { stop(); }

void Bridge::start() {
  impl_->reader_thread = std::thread([this] { impl_->read_loop(); });
  name_thread(impl_->reader_thread, "dds-intake");
  impl_->publisher_thread = std::thread([this] { impl_->publish_loop(); });
  name_thread(impl_->publisher_thread, "dds-publish");
}

void Bridge::stop() {
  impl_->stopping.store(true, std::memory_order_release);
  impl_->publisher_stop.raise();
  if (impl_->reader_thread.joinable()) {
    impl_->wake.trigger();
    impl_->reader_thread.join();
  }
  if (impl_->publisher_thread.joinable()) {
    impl_->publisher_thread.join();
  }
}

void Bridge::submit_own(std::size_t bus, const core::AdminRequest& request) {
  const std::lock_guard lock(impl_->own_mutex);
  impl_->own_requests.emplace_back(bus, request);
}

BridgeStats Bridge::stats() const {
  const Impl& i = *impl_;
  return BridgeStats{i.commands.load(),      i.setpoints.load(),        i.refused_setpoints.load(),
                     i.requests.load(),      i.refused_requests.load(), i.replies.load(),
                     i.state_samples.load(), i.write_failures.load()};
}

}  // namespace robstride::dds
