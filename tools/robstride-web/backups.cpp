// SPDX-License-Identifier: Apache-2.0
#include "backups.hpp"

#include <fmt/format.h>

#include "robstride/param_backup/param_backup.hpp"

namespace robstride_web {

namespace backup = robstride::param_backup;
using nlohmann::json;

namespace {

json failure_json(const Operation& op, const backup::Failure& failure) {
  const char* status = failure.kind == backup::Failure::Kind::bad_file      ? "refused"
                       : failure.kind == backup::Failure::Kind::unreachable ? "unreachable"
                                                                            : "failed";
  return outcome_json(op, false, status, failure.message);
}

}  // namespace

Backups::Backups(MakeRequester make_requester)
    : make_requester_(std::move(make_requester)), thread_([this] { work(); }) {}

Backups::~Backups() {
  {
    const std::lock_guard lock(mutex_);
    ending_ = true;
    stop_ = "robstride-web is stopping";
  }
  ready_.notify_one();
  thread_.join();
}

void Backups::start(Operation op, const std::string& motor, Done done) {
  std::string busy;
  {
    const std::lock_guard lock(mutex_);
    if (!job_) {
      running_motor_ = motor;
      stop_.reset();
      job_ = Job{std::move(op), std::move(done)};
      ready_.notify_one();
      return;
    }
    busy = fmt::format("{}: a {} of {} is running; one backup runs at a time: try again when it ends", op.op,
                       job_->op.op, running_motor_);
  }
  done(refusal_json(op, "busy", busy));
}

void Backups::stop(const std::string& motor, const std::string& why) {
  const std::lock_guard lock(mutex_);
  if (job_ && (motor.empty() || motor == running_motor_)) {
    stop_ = why;
  }
}

std::optional<std::string> Backups::stop_reason() {
  const std::lock_guard lock(mutex_);
  return stop_;
}

void Backups::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    ready_.wait(lock, [this] { return ending_ || job_.has_value(); });
    if (ending_) {
      return;
    }
    const Operation op = job_->op;
    lock.unlock();
    json reply;
    try {
      reply = carry_out(*make_requester_(), op);
    } catch (const std::exception& e) {  // no DDS client could be made: the gateway goes on
      reply = outcome_json(op, false, "failed", fmt::format("{}: {}; nothing was written", op.op, e.what()));
    }
    lock.lock();
    const Done done = std::move(job_->done);
    job_.reset();
    lock.unlock();
    done(std::move(reply));
    lock.lock();
  }
}

json Backups::carry_out(robstride::client::Requester& requester, const Operation& op) {
  const std::string motor = op.request.motor;
  json notes = json::array();
  const backup::Notes note = [&notes](const std::string& text) { notes.push_back(text); };
  if (op.op == "param_dump") {
    auto result = backup::dump(requester, motor, note);
    if (const auto* failure = std::get_if<backup::Failure>(&result)) {
      return failure_json(op, *failure);
    }
    const auto& dump = std::get<backup::Dump>(result);
    const bool whole = dump.not_read.empty();
    json out = outcome_json(op, whole, whole ? "ok" : "incomplete",
                            whole ? fmt::format("{} parameters of {} ({}, {}) read", dump.written, dump.motor.name,
                                                dump.motor.where, dump.motor.model)
                                  : backup::incomplete_message(motor, dump));
    out["file"] = dump.text;
    out["written"] = dump.written;
    out["not_read"] = dump.not_read;
    out["notes"] = std::move(notes);
    return out;
  }
  auto planned = backup::plan_load(requester, motor, op.file, "the file", op.force, "\"force\": true", note);
  if (const auto* failure = std::get_if<backup::Failure>(&planned)) {
    json out = failure_json(op, *failure);
    out["notes"] = std::move(notes);
    return out;
  }
  const auto& plan = std::get<backup::LoadPlan>(planned);
  const auto loaded = backup::load(requester, plan, op.request.store, [this] { return stop_reason(); });
  json out = loaded.failed ? failure_json(op, *loaded.failed)
                           : outcome_json(op, true, "ok",
                                          fmt::format("{} parameters of {} written and read back{}", loaded.written,
                                                      motor, op.request.store ? "; " + loaded.stored : std::string()));
  out["written"] = loaded.written;
  out["notes"] = std::move(notes);
  return out;
}

}  // namespace robstride_web
