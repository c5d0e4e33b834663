// SPDX-License-Identifier: Apache-2.0
#include "gateway.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"

namespace robstride_web {

namespace {

// Who else writes on the daemon's topics: said in the gateway's log (the journal under systemd).
void log_warnings(robstride::client::DaemonClient& client) {
  for (const std::string& warning : client.take_warnings()) {
    std::cerr << "robstride-web: " << warning << '\n';
  }
}

// How often the follower looks for new samples: the fastest a client may ask for state.
constexpr auto kFollowPeriod = std::chrono::microseconds(1'000'000 / kMaxStateHz);

const robstride::security::Identity* identity_of(const GatewayOptions& options) {
  return options.identity ? &*options.identity : nullptr;
}

// A client of the daemon for one backup or recording, made on its thread and gone with it.
std::unique_ptr<robstride::client::DaemonClient> client_of(const GatewayOptions& options) {
  return std::make_unique<robstride::client::DaemonClient>(options.domain, options.prefix, options.request_timeout_s,
                                                           identity_of(options), "robstride-web");
}

}  // namespace

Gateway::Gateway(const GatewayOptions& options, GatewaySink& sink)
    : sink_(sink),
      prefix_(options.prefix),
      request_timeout_s_(options.request_timeout_s),
      telemetry_(options.domain, options.prefix, options.request_timeout_s, identity_of(options), "robstride-web"),
      relay_(options.domain, options.prefix, options.request_timeout_s, identity_of(options), "robstride-web"),
      requester_(options.domain, options.prefix, options.request_timeout_s, identity_of(options), "robstride-web"),
      backups_([options]() -> std::unique_ptr<robstride::client::Requester> { return client_of(options); }),
      recordings_(options.recordings, [options] { return client_of(options); }),
      follower_([this] { follow(); }),
      requests_([this] { carry_out(); }) {}

Gateway::~Gateway() {
  {
    const std::lock_guard lock(jobs_mutex_);  // so the request thread cannot miss the wake-up
    stopping_.store(true);
  }
  jobs_ready_.notify_one();
  follower_.join();
  requests_.join();
}

void Gateway::finish(Open& open, const nlohmann::json& reply) {
  open.job.done(reply);
  const std::lock_guard lock(jobs_mutex_);
  --open_count_;
}

void Gateway::carry_out() {
  std::vector<Open> open;
  // The daemon answers within its own timeouts; beyond this the reply is not coming.
  const double reply_wait_s = request_timeout_s_ + 2.0;
  const auto reply_wait =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(reply_wait_s));
  std::vector<robstride::dds::msg::MotorSetpoint> jog_setpoints;
  while (!stopping_.load()) {
    std::deque<Job> fresh;
    jog_setpoints.clear();
    {
      std::unique_lock lock(jobs_mutex_);
      // While replies are awaited, look for them every 2 ms, and while jog streams run, send them
      // every kJogPeriod; otherwise sleep until a job comes.
      const auto ready = [this] { return stopping_.load() || !jobs_.empty(); };
      if (open.empty() && jogs_.size() == 0) {
        jobs_ready_.wait(lock, [&] { return ready() || jogs_.size() > 0; });  // a jog's start wakes it too
      } else {
        auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
        until = jogs_.size() == 0 ? until : std::min(until, next_jog_);
        jobs_ready_.wait_until(lock, until, ready);
      }
      fresh.swap(jobs_);
      const auto now = std::chrono::steady_clock::now();
      if (jogs_.size() > 0 && now >= next_jog_) {
        jog_setpoints = jogs_.due(now, layout());
        next_jog_ = std::max(next_jog_ + kJogPeriod, now);  // a starved thread skips, never bursts
      }
    }
    for (const auto& setpoint : jog_setpoints) {
      if (!requester_.send(setpoint)) {
        const std::lock_guard lock(jobs_mutex_);
        jogs_.stop_all("DDS refused a setpoint: stopped streaming");
      }
    }
    for (Job& job : fresh) {
      Open sent{0, std::move(job), std::chrono::steady_clock::now() + reply_wait};
      const auto id = requester_.post(sent.job.op.request);
      if (!id) {
        finish(sent, reply_json(sent.job.op, std::nullopt, requester_.unreachable_message()));
        continue;
      }
      sent.request_id = *id;
      open.push_back(std::move(sent));
    }
    requester_.take_replies([&](std::uint64_t request_id, const robstride::client::ReplyView& reply) {
      if (reply.status == robstride::core::AdminStatus::progress) {
        return;
      }
      const auto it = std::find_if(open.begin(), open.end(), [&](const Open& o) { return o.request_id == request_id; });
      if (it != open.end()) {
        finish(*it, reply_json(it->job.op, reply, ""));
        open.erase(it);
      }
    });
    const auto now = std::chrono::steady_clock::now();
    const auto contest = requester_.contest_refusal();
    std::erase_if(open, [&](Open& o) {
      if (contest) {
        finish(o, reply_json(o.job.op, contest, ""));
        return true;
      }
      if (now < o.deadline) {
        return false;
      }
      finish(o, refusal_json(o.job.op, "timeout",
                             fmt::format("{}: no reply from robstrided in {:.1f} s; it may still carry it out: check "
                                         "the motor's state",
                                         o.job.op.op, reply_wait_s)));
      return true;
    });
    log_warnings(requester_);
  }
}

void Gateway::follow() {
  bool was_alive = false;
  while (!stopping_.load()) {
    bool changed = false;
    telemetry_.take_state([&](const robstride::client::BusView& bus) {
      const std::lock_guard lock(mutex_);
      const auto it = std::find_if(buses_.begin(), buses_.end(), [&](const auto& b) { return b.bus == bus.bus; });
      if (it == buses_.end()) {
        buses_.push_back(bus);
      } else {
        *it = bus;
      }
      changed = true;
    });
    const bool alive = telemetry_.daemon_alive();
    if (changed || alive != was_alive) {
      const std::lock_guard lock(mutex_);
      state_ = std::make_shared<const std::string>(state_json(buses_, alive).dump());
    }
    if (alive != was_alive) {
      sink_.on_daemon_alive(alive);
    }
    was_alive = alive;
    telemetry_.take_events([&](const robstride::client::EventView& e) {
      auto text = std::make_shared<const std::string>(event_json(e).dump());
      {
        const std::lock_guard lock(mutex_);
        recent_events_.push_back(text);
        if (recent_events_.size() > kRecentEvents) {
          recent_events_.pop_front();
        }
      }
      sink_.on_event(std::move(text));
    });
    telemetry_.take_diagnostics([&](const robstride::dds::msg::BusDiagnostics& d) {
      sink_.on_diagnostics(std::make_shared<const std::string>(diagnostics_json(d).dump()));
    });
    telemetry_.take_parameters([&](const robstride::dds::msg::Parameters& p) {
      auto text = std::make_shared<const std::string>(parameters_json(p).dump());
      {
        const std::lock_guard lock(mutex_);
        parameters_ = text;
      }
      sink_.on_parameters(std::move(text));
    });
    log_warnings(telemetry_);
    for (const auto topic : robstride::recording::all_topics()) {
      if (!sink_.wants_samples()) {
        break;
      }
      relay_.take_serialized(topic, [&](std::span<const std::byte> cdr, std::int64_t written_ns) {
        sink_.on_sample(topic, cdr, written_ns);
      });
    }
    relay_.take_warnings();  // the same writers telemetry_ has told of already
    std::this_thread::sleep_for(kFollowPeriod);
  }
}

std::shared_ptr<const std::string> Gateway::latest_state() const {
  const std::lock_guard lock(mutex_);
  return state_;
}

std::shared_ptr<const std::string> Gateway::latest_parameters() const {
  const std::lock_guard lock(mutex_);
  return parameters_;
}

std::vector<robstride::client::BusView> Gateway::layout() const {
  const std::lock_guard lock(mutex_);
  return buses_;
}

std::vector<std::shared_ptr<const std::string>> Gateway::recent_events() const {
  const std::lock_guard lock(mutex_);
  return {recent_events_.begin(), recent_events_.end()};
}

const robstride::client::MotorView* Gateway::find_motor(const std::string& motor) const {
  for (const auto& bus : buses_) {
    for (const auto& m : bus.motors) {
      if (m.name == motor || fmt::format("{}:{}", bus.bus, m.id) == motor) {
        return &m;
      }
    }
  }
  return nullptr;
}

std::optional<std::string> Gateway::model_of(const std::string& motor) const {
  const std::lock_guard lock(mutex_);
  const auto* m = find_motor(motor);
  return m != nullptr ? std::optional<std::string>(m->model) : std::nullopt;
}

bool Gateway::submit(Operation op, Done done) {
  if (op.where == Operation::Where::backups) {
    const std::string motor = motor_named(op.request.motor).value_or(op.request.motor);
    backups_.start(std::move(op), motor, std::move(done));
    return true;
  }
  if (op.where == Operation::Where::recorder) {
    if (op.op == "record_stop") {
      done(outcome_json(op, true, "ok", recordings_.stop()));
      return true;
    }
    std::vector<robstride::recording::Recorded> topics;
    for (const auto& name : op.topics) {
      topics.push_back(*robstride::recording::topic_named(name));  // checked when parsed
    }
    const auto started = recordings_.start(op.seconds, topics);
    done(outcome_json(op, started.ok, started.ok ? "ok" : "refused", started.message));
    return true;
  }
  {
    const std::lock_guard lock(jobs_mutex_);
    if (op.request.op == robstride::dds::wire::kOpEstop) {
      jogs_.stop_all("the e-stop: stopped streaming");
      backups_.stop("", "the e-stop");
    } else if (op.request.op == robstride::dds::wire::to_wire(robstride::core::AdminOp::disable)) {
      if (const auto name = motor_named(op.request.motor)) {
        jogs_.stop(*name, "disabled: stopped streaming");
        backups_.stop(*name, *name + " was disabled");
      }
    }
    if (open_count_ >= kQueueCapacity) {
      return false;
    }
    ++open_count_;
    jobs_.push_back(Job{std::move(op), std::move(done)});
  }
  jobs_ready_.notify_one();
  return true;
}

JogStreams::Outcome Gateway::jog(std::uint64_t session, const Jog& jog, JogStreams::Notify notify) {
  JogStreams::Outcome outcome{};
  {
    const std::lock_guard lock(jobs_mutex_);
    if (jogs_.size() == 0) {
      next_jog_ = std::chrono::steady_clock::now();
    }
    outcome = jogs_.hold(session, jog, std::chrono::steady_clock::now(), std::move(notify));
  }
  jobs_ready_.notify_one();
  return outcome;
}

void Gateway::stop_jog(const std::string& motor, const std::string& why) {
  const std::lock_guard lock(jobs_mutex_);
  jogs_.stop(motor, why);
}

void Gateway::stop_jogs_of(std::uint64_t session, const std::string& why) {
  const std::lock_guard lock(jobs_mutex_);
  jogs_.stop_session(session, why);
}

std::optional<std::string> Gateway::motor_named(const std::string& motor) const {
  const std::lock_guard lock(mutex_);
  const auto* m = find_motor(motor);
  return m != nullptr ? std::optional<std::string>(m->name) : std::nullopt;
}

bool Gateway::can_command() const noexcept { return requester_.can_command(); }

}  // namespace robstride_web
