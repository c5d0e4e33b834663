#include "robstride/dds/entity.hpp"

#include <fmt/format.h>

namespace robstride::dds {

dds_entity_t check(dds_entity_t result, const char* what) {
  if (result < 0) {
    throw DdsError(fmt::format("{} failed: {}", what, dds_strretcode(result)));
  }
  return result;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) {
      dds_delete(handle_);
    }
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) {
    dds_delete(handle_);
  }
}

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::~Qos() {
  if (qos_ != nullptr) {
    dds_delete_qos(qos_);
  }
}

Qos& Qos::reliable(dds_duration_t max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, max_blocking);
  return *this;
}

Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}

Qos& Qos::keep_last(int32_t depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}

Qos& Qos::user_data(const std::string& text) {
  dds_qset_userdata(qos_, text.data(), text.size());
  return *this;
}

Qos& Qos::automatic_liveliness(dds_duration_t lease) {
  dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, lease);
  return *this;
}

Qos& Qos::deadline(dds_duration_t period) {
  dds_qset_deadline(qos_, period);
  return *this;
}

std::string guid_text(const dds_guid_t& guid) {
  std::string text;
  for (const std::uint8_t byte : guid.v) {
    text += fmt::format("{:02x}", byte);
  }
  return text;
}

std::optional<PublicationInfo> matched_publication(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) {
    return std::nullopt;
  }
  PublicationInfo info{guid_text(endpoint->key), guid_text(endpoint->participant_key), {}};
  void* data = nullptr;
  std::size_t size = 0;
  if (endpoint->qos != nullptr && dds_qget_userdata(endpoint->qos, &data, &size) && data != nullptr) {
    info.user_data.assign(static_cast<const char*>(data), size);
    dds_free(data);
  }
  dds_builtintopic_free_endpoint(endpoint);
  return info;
}

std::vector<dds_instance_handle_t> matched_publications(dds_entity_t reader) {
  std::vector<dds_instance_handle_t> handles(64);
  while (true) {
    const dds_return_t n = dds_get_matched_publications(reader, handles.data(), handles.size());
    if (n < 0) {
      return {};
    }
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      return handles;
    }
    handles.resize(static_cast<std::size_t>(n));
  }
}

Participant::Participant(dds_domainid_t domain)
    : Entity(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

Topic::Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor, const std::string& name,
             const Qos& qos)
    : Entity(check(dds_create_topic(participant.handle(), &descriptor, name.c_str(), qos.get(), nullptr),
                   "dds_create_topic")) {}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

void GuardCondition::trigger() { check(dds_set_guardcondition(handle(), true), "dds_set_guardcondition"); }

void GuardCondition::reset() {
  bool was = false;
  check(dds_take_guardcondition(handle(), &was), "dds_take_guardcondition");
}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

void WaitSet::attach(const Entity& entity) {
  check(dds_waitset_attach(handle(), entity.handle(), static_cast<dds_attach_t>(entity.handle())),
        "dds_waitset_attach");
}

int WaitSet::wait(dds_duration_t timeout) {
  return check(dds_waitset_wait(handle(), nullptr, 0, timeout), "dds_waitset_wait");
}

ReadCondition::ReadCondition(const Entity& reader)
    : Entity(check(dds_create_readcondition(reader.handle(), DDS_ANY_STATE), "dds_create_readcondition")) {}

}  // namespace robstride::dds
