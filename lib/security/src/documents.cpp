// SPDX-License-Identifier: Apache-2.0
#include "robstride/security/documents.hpp"

#include <fmt/format.h>

#include <vector>

#include "robstride/dds/messages.hpp"

namespace robstride::security {

namespace {

// Cyclone's access-control plugin reads domain ids up to 230 only.
constexpr const char* kDomains = "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

std::string topic_list(const std::vector<std::string>& topics) {
  std::string text;
  for (const auto& topic : topics) {
    text += fmt::format("<topic>{}</topic>", topic);
  }
  return text;
}

std::string criterion(const char* kind, const std::vector<std::string>& topics, const std::string& partition = {}) {
  const std::string partitions =
      partition.empty() ? std::string() : fmt::format("<partitions><partition>{}</partition></partitions>", partition);
  return fmt::format("\n        <{0}><topics>{1}</topics>{2}</{0}>", kind, topic_list(topics), partitions);
}

}  // namespace

std::string_view protection_name(Protection protection) { return protection == Protection::sign ? "sign" : "encrypt"; }

std::optional<Protection> parse_protection(std::string_view name) {
  if (name == "sign") {
    return Protection::sign;
  }
  if (name == "encrypt") {
    return Protection::encrypt;
  }
  return std::nullopt;
}

std::string governance_xml(const std::string& prefix, Protection protection) {
  const std::string kind = protection == Protection::sign ? "SIGN" : "ENCRYPT";
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      {0}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>{1}*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>{2}</metadata_protection_kind>
          <data_protection_kind>{2}</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>false</enable_read_access_control>
          <enable_write_access_control>false</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     kDomains, prefix, kind);
}

std::string permissions_xml(const Grant& grant, const std::string& prefix) {
  const dds::TopicNames t(prefix);
  const std::vector<std::string> daemon_output = {t.state, t.reply, t.parameters, t.diagnostics, t.events};
  std::string rules;
  switch (grant.role) {
    case dds::Role::daemon:
      rules = criterion("publish", daemon_output) + criterion("subscribe", {t.command}) +
              criterion("subscribe", {t.request}, dds::kRequestPartitions);
      break;
    case dds::Role::controller:
    case dds::Role::operator_role:
      rules = criterion("publish", {t.command}) +
              criterion("publish", {t.request}, dds::request_partition(grant.role, grant.identity)) +
              criterion("subscribe", daemon_output);
      break;
    case dds::Role::observer:
      rules = criterion("publish", {t.request}, dds::request_partition(grant.role, grant.identity)) +
              criterion("subscribe", daemon_output);
      break;
  }
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{0}">
      <subject_name>{1}</subject_name>
      <validity><not_before>{2}</not_before><not_after>{3}</not_after></validity>
      <!-- role: {4} -->
      <allow_rule>
        {5}{6}
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
                     grant.identity, grant.subject, grant.not_before, grant.not_after, dds::role_name(grant.role),
                     kDomains, rules);
}

std::optional<std::string> element_text(std::string_view document, std::string_view tag) {
  const std::string open = fmt::format("<{}>", tag);
  const std::string close = fmt::format("</{}>", tag);
  const auto start = document.find(open);
  if (start == std::string_view::npos) {
    return std::nullopt;
  }
  const auto from = start + open.size();
  const auto end = document.find(close, from);
  if (end == std::string_view::npos) {
    return std::nullopt;
  }
  return std::string(document.substr(from, end - from));
}

}  // namespace robstride::security
