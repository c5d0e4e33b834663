// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/bridge.hpp"

#include <unistd.h>

#include <thread>

#include "hand_off.hpp"
#include "intake.hpp"
#include "publisher.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/rt/thread_name.hpp"

namespace robstride::dds {

namespace {

std::vector<core::BusInbox> inboxes_of(const std::vector<core::BusLoop*>& buses) {
  std::vector<core::BusInbox> out;
  out.reserve(buses.size());
  for (core::BusLoop* loop : buses) {
    out.push_back(loop->take_inbox());
  }
  return out;
}

std::vector<core::BusOutbox> outboxes_of(const std::vector<core::BusLoop*>& buses) {
  std::vector<core::BusOutbox> out;
  out.reserve(buses.size());
  for (core::BusLoop* loop : buses) {
    out.push_back(loop->take_outbox());
  }
  return out;
}

}  // namespace

// The participant and topics, and the two threads that share them: the intake (readers,
// inboxes) and the publisher (writers, outboxes, observer), joined by the hand-off queues.
struct Bridge::Impl {
  Impl(const BridgeSettings& s, const std::vector<core::BusLoop*>& buses, BusObserver* observer)
      : names(s.topic_prefix),
        participant(static_cast<dds_domainid_t>(s.domain), s.security ? &*s.security : nullptr),
        state_topic(participant, robstride_msgs_msg_dds__BusState__desc, names.state, Qos()),
        command_topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, Qos()),
        request_topic(participant, robstride_msgs_msg_dds__Request__desc, names.request, Qos()),
        reply_topic(participant, robstride_msgs_msg_dds__Reply__desc, names.reply, Qos()),
        parameters_topic(participant, robstride_msgs_msg_dds__Parameters__desc, names.parameters, Qos()),
        diagnostics_topic(participant, robstride_msgs_msg_dds__BusDiagnostics__desc, names.diagnostics, Qos()),
        events_topic(participant, robstride_msgs_msg_dds__Event__desc, names.events, Qos()),
        on_thread_death(s.on_thread_death),
        intake(s, participant, command_topic, request_topic, inboxes_of(buses), notes, finished),
        publisher(s, participant,
                  PublisherTopics{state_topic, reply_topic, parameters_topic, diagnostics_topic, events_topic},
                  daemon_announcement(s.topic_prefix, ProcessStamp::of_self()), outboxes_of(buses), observer, notes,
                  finished, intake.wake()) {}

  TopicNames names;
  Participant participant;
  Topic state_topic, command_topic, request_topic, reply_topic, parameters_topic, diagnostics_topic, events_topic;
  NoteChannel notes;
  FinishedTags finished;
  core::ThreadDeathHandler on_thread_death;
  Intake intake;
  Publisher publisher;
  std::thread intake_thread;
  std::thread publisher_thread;
};

Bridge::Bridge(const BridgeSettings& settings, std::vector<core::BusLoop*> buses, BusObserver* observer)
    : impl_(std::make_unique<Impl>(settings, buses, observer)) {}

Bridge::~Bridge() { stop(); }

void Bridge::start() {
  impl_->intake_thread = std::thread(
      [this] { core::run_guarded(kIntakeThread, impl_->on_thread_death, [this] { impl_->intake.run(); }); });
  rt::name_thread(impl_->intake_thread, kIntakeThread);
  impl_->publisher_thread = std::thread(
      [this] { core::run_guarded(kPublisherThread, impl_->on_thread_death, [this] { impl_->publisher.run(); }); });
  rt::name_thread(impl_->publisher_thread, kPublisherThread);
}

void Bridge::stop() {
  // The intake first: what it hands over by then, the publisher still sends.
  impl_->intake.stop();
  if (impl_->intake_thread.joinable()) {
    impl_->intake_thread.join();
  }
  impl_->notes.flush();
  impl_->publisher.stop();
  if (impl_->publisher_thread.joinable()) {
    impl_->publisher_thread.join();
  }
}

void Bridge::submit_own(std::size_t bus, const core::AdminRequest& request) { impl_->intake.submit_own(bus, request); }

BridgeStats Bridge::stats() const {
  const Impl& i = *impl_;
  return BridgeStats{i.intake.commands(),         i.intake.setpoints(),        i.intake.refused_setpoints(),
                     i.intake.requests(),         i.intake.refused_requests(), i.publisher.replies(),
                     i.publisher.state_samples(), i.publisher.write_failures()};
}

}  // namespace robstride::dds
