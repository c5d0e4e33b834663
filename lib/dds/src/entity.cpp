// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/entity.hpp"

#include <fmt/format.h>

#include "robstride/dds/security_files.hpp"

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
  // What a transient-local writer keeps for late joiners is its durability service's depth, which
  // is 1 by default in Cyclone, not the history's: without this a late reader got the last event,
  // reply or bus only.
  dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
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

Qos& Qos::partition(const std::string& name) {
  dds_qset_partition1(qos_, name.c_str());
  return *this;
}

Qos& Qos::property(const std::string& name, const std::string& value) {
  dds_qset_prop(qos_, name.c_str(), value.c_str());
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
  PublicationInfo info{guid_text(endpoint->key), guid_text(endpoint->participant_key), {}, {}};
  void* data = nullptr;
  std::size_t size = 0;
  if (endpoint->qos != nullptr && dds_qget_userdata(endpoint->qos, &data, &size) && data != nullptr) {
    info.user_data.assign(static_cast<const char*>(data), size);
    dds_free(data);
  }
  std::uint32_t count = 0;
  char** names = nullptr;
  if (endpoint->qos != nullptr && dds_qget_partition(endpoint->qos, &count, &names)) {
    for (std::uint32_t i = 0; i < count; ++i) {
      info.partitions.emplace_back(names[i]);
      dds_free(names[i]);
    }
    dds_free(static_cast<void*>(names));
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

namespace {

std::string file_uri(const std::filesystem::path& path) { return "file:" + std::filesystem::absolute(path).string(); }

// The participant QoS properties of the DDS Security specification that load Cyclone's plugins
// and name the files; they take precedence over any <Security> in CYCLONEDDS_URI.
Qos security_qos(const SecurityFiles& files) {
  const std::filesystem::path plugins = security_plugin_dir();
  Qos q;
  const auto library = [&q, &plugins](const std::string& kind, const std::string& file, const std::string& init,
                                      const std::string& finalize) {
    q.property("dds.sec." + kind + ".library.path", (plugins / file).string());
    q.property("dds.sec." + kind + ".library.init", init);
    q.property("dds.sec." + kind + ".library.finalize", finalize);
  };
  library("auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication");
  library("access", "libdds_security_ac.so", "init_access_control", "finalize_access_control");
  library("crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto");
  q.property("dds.sec.auth.identity_ca", file_uri(files.identity_ca));
  q.property("dds.sec.auth.identity_certificate", file_uri(files.certificate));
  q.property("dds.sec.auth.private_key", file_uri(files.private_key));
  q.property("dds.sec.access.governance", file_uri(files.governance));
  q.property("dds.sec.access.permissions_ca", file_uri(files.permissions_ca));
  q.property("dds.sec.access.permissions", file_uri(files.permissions));
  return q;
}

dds_entity_t create_participant(dds_domainid_t domain, const SecurityFiles* security) {
  if (security == nullptr) {
    return check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
  }
  const Qos q = security_qos(*security);
  const dds_entity_t participant = dds_create_participant(domain, q.get(), nullptr);
  if (participant < 0) {
    throw DdsError(fmt::format(
        "dds_create_participant with DDS Security failed: {}; check the identity ({}) with robstrided --check or "
        "robstridectl security check, and that the plugins are in {}",
        dds_strretcode(participant), security->certificate.string(), security_plugin_dir().string()));
  }
  return participant;
}

}  // namespace

Participant::Participant(dds_domainid_t domain, const SecurityFiles* security)
    : Entity(create_participant(domain, security)) {}

Topic::Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor, const std::string& name,
             const Qos& qos)
    : Entity(check(dds_create_topic(participant.handle(), &descriptor, name.c_str(), qos.get(), nullptr),
                   "dds_create_topic")) {}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

void GuardCondition::trigger() noexcept { static_cast<void>(dds_set_guardcondition(handle(), true)); }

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
