// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/scan_run.hpp"

#include <algorithm>
#include <span>

namespace robstride::core {

namespace rp = protocol;

bool ScanRun::valid(const AdminRequest& request) noexcept {
  const bool ids_ok = request.scan_first >= 1 && request.scan_first <= request.scan_last && request.scan_last <= 127;
  return ids_ok && request.host_id_count > 0 && request.host_id_count <= request.host_ids.size();
}

void ScanRun::start(const AdminRequest& request, AdminResult& result, std::int64_t now_ns) noexcept {
  op_ = request;
  tally_ = ScanTally(request.scan_first, request.scan_last);
  scan_id_ = request.scan_first;
  scan_host_ = 0;
  waiting_ = false;
  next_probe_ns_ = now_ns;
  result.to_probe = static_cast<std::uint16_t>(request.scan_last - request.scan_first + 1);
}

bool ScanRun::listens_for_host(std::uint8_t host_id) const noexcept {
  const std::span<const std::uint8_t> asked(op_.host_ids.data(),
                                            std::min<std::size_t>(op_.host_id_count, op_.host_ids.size()));
  return std::find(asked.begin(), asked.end(), host_id) != asked.end();
}

ScanRun::Tick ScanRun::step(std::int64_t now_ns, ProbeSink& probes, AdminResult& result) noexcept {
  if (waiting_ && now_ns >= deadline_ns_) {
    waiting_ = false;
    if (++scan_host_ >= op_.host_id_count) {
      scan_host_ = 0;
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
  if (probes.send_probe(rp::GetDeviceId{op_.host_ids[scan_host_], scan_id_})) {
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
  const auto* found = std::get_if<rp::DeviceIdReply>(&reply);
  if (found == nullptr || can_id > scan_id_) {
    return;  // ids not probed yet cannot be answering
  }
  const std::uint8_t host = can_id == scan_id_ ? op_.host_ids[scan_host_] : op_.host_ids[0];
  tally_.record(result, ScanFound{can_id, host, found->uid});
  if (can_id == scan_id_ && waiting_) {
    waiting_ = false;
    scan_host_ = 0;
    ++scan_id_;
    next_probe_ns_ = std::max(next_probe_ns_, now_ns);
  }
}

}  // namespace robstride::core
