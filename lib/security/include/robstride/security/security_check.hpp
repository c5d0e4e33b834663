// SPDX-License-Identifier: Apache-2.0
#pragma once

// Checks the six files of a DDS Security identity before a participant is made
// of them, so that a mistake is named with its file and its remedy instead of
// surfacing as "dds_create_participant failed" or as silence on the wire.

#include <ctime>
#include <string>
#include <vector>

#include "robstride/dds/security_files.hpp"

namespace robstride::security {

struct IdentityReport {
  std::vector<std::string> problems;  // empty: every file is fine
  std::string subject;                // the certificate's, RFC 2253
  std::string name;                   // its CN
  std::string role;                   // its OU
  std::string not_after;              // the certificate's end, UTC
};

IdentityReport check_identity(const dds::SecurityFiles& files, std::time_t now = std::time(nullptr));

}  // namespace robstride::security
