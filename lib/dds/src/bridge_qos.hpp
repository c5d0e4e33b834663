// SPDX-License-Identifier: Apache-2.0
// The QoS of the bridge's own readers and writers.
#pragma once

#include <string>

#include "robstride/dds/access_policy.hpp"
#include "robstride/dds/entity.hpp"
#include "robstride/dds/messages.hpp"

namespace robstride::dds {

// A profile with the daemon's announcement in USER_DATA: clients trust only writers that carry it.
inline Qos announced(void (*profile)(Qos&), const std::string& announcement) {
  Qos q = Qos::with(profile);
  q.user_data(announcement);
  return q;
}

// Secured, requests are read in every role partition: the writer's partition names its sender.
inline Qos request_reader_qos(bool secured) {
  Qos q = Qos::with(qos::request);
  if (secured) {
    q.partition(kRequestPartitions);
  }
  return q;
}

inline Qos state_writer_qos(double state_rate_hz, const std::string& announcement) {
  Qos q = announced(qos::state, announcement);
  q.deadline(qos::state_deadline(state_rate_hz));
  return q;
}

}  // namespace robstride::dds
