// SPDX-License-Identifier: Apache-2.0
#pragma once

// The one thin C++ layer over Cyclone DDS's C API: every dds_* call of the
// project is here or in this library's sources. Entities are move-only
// handles deleted with their owner; failures throw DdsError naming the call.

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace robstride::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Returns `result` when it is a valid entity or return code; throws naming `what` otherwise.
dds_entity_t check(dds_entity_t result, const char* what);

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  ~Entity();

  [[nodiscard]] dds_entity_t handle() const noexcept { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

// Quality of service, built fluently: Qos().reliable().keep_last(1).
class Qos {
 public:
  Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
  Qos& operator=(Qos&&) = delete;
  ~Qos();

  // A Qos set up by `profile(Qos&)`, e.g. Qos::with(qos::state).
  template <typename Profile>
  static Qos with(Profile&& profile) {
    Qos q;
    profile(q);
    return q;
  }

  Qos& reliable(dds_duration_t max_blocking = DDS_MSECS(100));
  Qos& best_effort();
  Qos& keep_last(int32_t depth);
  Qos& transient_local();
  // Text every matched reader or writer can see: who this endpoint is (see Announcement).
  Qos& user_data(const std::string& text);
  // The writer asserts its liveliness itself; a reader hears of it within `lease`.
  Qos& automatic_liveliness(dds_duration_t lease);
  // A sample at least every `period` (per instance); both sides are told when one is late.
  Qos& deadline(dds_duration_t period);
  // The one partition this endpoint is in (DDS wildcards allowed on a reader).
  Qos& partition(const std::string& name);
  Qos& property(const std::string& name, const std::string& value);
  [[nodiscard]] const dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

// A remote writer as discovery describes it: who wrote a sample.
struct PublicationInfo {
  std::string guid;                     // the writer's GUID, as 32 hex digits
  std::string participant_guid;         // its participant's
  std::string user_data;                // the writer's USER_DATA text, empty when it has none
  std::vector<std::string> partitions;  // the writer's PARTITION QoS (none: the default partition)
};

// 16 GUID bytes as 32 lowercase hex digits.
std::string guid_text(const dds_guid_t& guid);
std::optional<PublicationInfo> matched_publication(dds_entity_t reader, dds_instance_handle_t writer);
std::vector<dds_instance_handle_t> matched_publications(dds_entity_t reader);

struct SecurityFiles;

class Participant : public Entity {
 public:
  // With `security`, the participant authenticates, is access-controlled and protects its
  // traffic with Cyclone's builtin plugins and these files; without, it joins in the clear.
  explicit Participant(dds_domainid_t domain, const SecurityFiles* security = nullptr);
};

class Topic : public Entity {
 public:
  Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor, const std::string& name,
        const Qos& qos);
};

// A writer of samples of the generated C type T.
template <typename T>
class Writer : public Entity {
 public:
  Writer(const Participant& participant, const Topic& topic, const Qos& qos)
      : Entity(
            check(dds_create_writer(participant.handle(), topic.handle(), qos.get(), nullptr), "dds_create_writer")) {}

  // False when DDS refused the sample (the error is counted by the caller).
  bool write(const T& sample) noexcept { return dds_write(handle(), &sample) >= 0; }

  [[nodiscard]] std::uint32_t matched_readers() const noexcept {
    dds_publication_matched_status_t status{};
    return dds_get_publication_matched_status(handle(), &status) >= 0 ? status.current_count : 0;
  }
};

// A reader of samples of the generated C type T; take() lends them without copying.
template <typename T>
class Reader : public Entity {
 public:
  static constexpr std::size_t kBatch = 32;

  Reader(const Participant& participant, const Topic& topic, const Qos& qos)
      : Entity(
            check(dds_create_reader(participant.handle(), topic.handle(), qos.get(), nullptr), "dds_create_reader")) {}

  // Calls visit(const T&) for each valid sample taken; returns how many.
  template <typename Visitor>
  std::size_t take(Visitor&& visit) {
    return take_with_writer([&visit](const T& sample, dds_instance_handle_t) { visit(sample); });
  }

  // Calls visit(const T&, writer) for each valid sample taken, with the instance handle of the
  // writer that wrote it (publication(writer) describes that writer); returns how many.
  template <typename Visitor>
  std::size_t take_with_writer(Visitor&& visit) {
    std::size_t total = 0;
    while (true) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(handle(), samples, infos, kBatch, kBatch);
      if (n <= 0) {
        return total;
      }
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          visit(*static_cast<const T*>(samples[i]), infos[i].publication_handle);
          ++total;
        }
      }
      dds_return_loan(handle(), samples, n);
    }
  }

  // Calls visit(cdr, writer, source_timestamp_ns) for each valid sample taken, with the sample as
  // it came over the wire: its CDR, encapsulation header first (what a recording keeps, so a
  // reader decodes it with the type's ROS 2 definition). Returns how many.
  template <typename Visitor>
  std::size_t take_serialized(Visitor&& visit) {
    std::size_t total = 0;
    std::vector<std::byte> bytes;
    while (true) {
      ddsi_serdata* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_takecdr(handle(), samples, kBatch, infos, DDS_ANY_STATE);
      if (n <= 0) {
        return total;
      }
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          bytes.resize(ddsi_serdata_size(samples[i]));
          ddsi_serdata_to_ser(samples[i], 0, bytes.size(), bytes.data());
          visit(std::span<const std::byte>(bytes), infos[i].publication_handle, infos[i].source_timestamp);
          ++total;
        }
        ddsi_serdata_unref(samples[i]);
      }
    }
  }

  [[nodiscard]] std::uint32_t matched_writers() const noexcept {
    dds_subscription_matched_status_t status{};
    return dds_get_subscription_matched_status(handle(), &status) >= 0 ? status.current_count : 0;
  }
  [[nodiscard]] std::optional<PublicationInfo> publication(dds_instance_handle_t writer) const {
    return matched_publication(handle(), writer);
  }
  [[nodiscard]] std::vector<dds_instance_handle_t> publications() const { return matched_publications(handle()); }
  // Samples the deadline QoS saw missing so far (0 without a deadline).
  [[nodiscard]] std::uint32_t missed_deadlines() const noexcept {
    dds_requested_deadline_missed_status_t status{};
    return dds_get_requested_deadline_missed_status(handle(), &status) >= 0 ? status.total_count : 0;
  }
  // Writers whose liveliness this reader currently sees.
  [[nodiscard]] std::uint32_t alive_writers() const noexcept {
    dds_liveliness_changed_status_t status{};
    return dds_get_liveliness_changed_status(handle(), &status) >= 0 ? status.alive_count : 0;
  }
};

class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  // Raises it. It cannot fail on a live guard; should it, the waiter only wakes at its wait's
  // timeout, so it returns nothing and never throws (it is called from noexcept stop paths).
  void trigger() noexcept;
  // Lowers it again (after a wait it woke): a raised guard keeps every wait returning at once.
  void reset();
};

// Waits, on a non-real-time thread, until a reader has data or a guard fires.
class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);
  void attach(const Entity& entity);
  // Waits up to `timeout`; returns how many attached entities triggered.
  int wait(dds_duration_t timeout);
};

// Triggers a waitset while `reader` holds samples not yet taken.
class ReadCondition : public Entity {
 public:
  explicit ReadCondition(const Entity& reader);
};

}  // namespace robstride::dds
