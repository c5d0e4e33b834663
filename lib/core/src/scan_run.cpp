// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/scan_run.hpp"

#include <algorithm>
#include <span>

#include "robstride/protocol/firmware.hpp"

namespace robstride::core {

namespace rp = protocol;

rp::Message mit_scan_probe(std::uint8_t host_id, std::uint8_t motor_id) noexcept {
  return rp::ParamRead{host_id, motor_id, rp::param_index::run_mode};
}

bool is_mit_scan_answer(const rp::Message& reply) noexcept {
  const auto* read = std::get_if<rp::ParamReadReply>(&reply);
  return read != nullptr && read->index == rp::param_index::run_mode;
}

bool ScanRun::valid(const AdminRequest& request) noexcept {
  const bool ids_ok = request.scan_first >= 1 && request.scan_first <= request.scan_last && request.scan_last <= 127 &&
                      request.scan_protocols <= ScanProtocols::mit_only;
  return ids_ok && request.host_id_count > 0 && request.host_id_count <= request.host_ids.size();
}

void ScanRun::start(const AdminRequest& request, AdminResult& result, std::int64_t now_ns) noexcept {
  op_ = request;
  tally_ = ScanTally(request.scan_first, request.scan_last);
  scan_id_ = request.scan_first;
  scan_host_ = first_probe();
  waiting_ = false;
  next_probe_ns_ = now_ns;
  result.to_probe = static_cast<std::uint16_t>(static_cast<std::size_t>(request.scan_last - request.scan_first + 1) *
                                               (last_probe() - first_probe() + 1));
}

std::size_t ScanRun::first_probe() const noexcept {
  return op_.scan_protocols == ScanProtocols::mit_only ? op_.host_id_count : 0;
}

std::size_t ScanRun::last_probe() const noexcept {
  return op_.scan_protocols == ScanProtocols::private_only ? op_.host_id_count - 1 : op_.host_id_count;
}

void ScanRun::next_id(std::int64_t now_ns) noexcept {
  waiting_ = false;
  scan_host_ = first_probe();
  ++scan_id_;
  next_probe_ns_ = std::max(next_probe_ns_, now_ns);
}

bool ScanRun::listens_for_host(std::uint8_t host_id) const noexcept {
  const std::span<const std::uint8_t> asked(op_.host_ids.data(),
                                            std::min<std::size_t>(op_.host_id_count, op_.host_ids.size()));
  return std::find(asked.begin(), asked.end(), host_id) != asked.end();
}

ScanRun::Tick ScanRun::step(std::int64_t now_ns, ProbeSink& probes, AdminResult& result) noexcept {
  if (waiting_ && now_ns >= deadline_ns_) {
    waiting_ = false;
    if (++scan_host_ > last_probe()) {
      scan_host_ = first_probe();
      ++scan_id_;
    }
  }
  if (waiting_ || now_ns < next_probe_ns_) {
    return Tick::waiting;
  }
  if (scan_id_ > op_.scan_last) {
    ScanTally::sort(result);
    return Tick::done;
  }
  const bool sent = scan_host_ < op_.host_id_count
                        ? probes.send_probe(rp::GetDeviceId{op_.host_ids[scan_host_], scan_id_})
                        : probes.send_mit_probe(mit_scan_probe(op_.host_ids[0], scan_id_));
  if (sent) {
    ++probes_sent_;
  }
  ++result.probed;
  waiting_ = true;
  deadline_ns_ = now_ns + kProbeTimeoutNs;
  next_probe_ns_ = now_ns + probe_interval_ns_;
  return result.probed % 16 == 0 ? Tick::progress : Tick::waiting;
}

void ScanRun::on_reply(std::uint8_t can_id, const rp::Message& reply, std::int64_t now_ns,
                       AdminResult& result) noexcept {
  const auto* device = std::get_if<rp::DeviceIdReply>(&reply);
  if (device == nullptr || can_id > scan_id_ || op_.scan_protocols == ScanProtocols::mit_only) {
    return;  // ids not probed yet cannot be answering
  }
  const bool current = can_id == scan_id_ && scan_host_ < op_.host_id_count;
  found(ScanFound{can_id, current ? op_.host_ids[scan_host_] : op_.host_ids[0], device->uid}, now_ns, result);
}

void ScanRun::on_mit_reply(std::uint8_t can_id, const rp::Message& reply, std::int64_t now_ns,
                           AdminResult& result) noexcept {
  if (!probes_mit() || !is_mit_scan_answer(reply) || can_id > scan_id_) {
    return;
  }
  found(ScanFound{can_id, 0, {}, rp::Protocol::mit}, now_ns, result);
}

void ScanRun::found(const ScanFound& motor, std::int64_t now_ns, AdminResult& result) noexcept {
  tally_.record(result, motor);
  if (motor.id == scan_id_ && waiting_) {
    next_id(now_ns);
  }
}

}  // namespace robstride::core
