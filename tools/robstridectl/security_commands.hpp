// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>

#include "robstride/security/keystore.hpp"

namespace robstridectl {

struct SecurityInitOptions {
  std::string dir;
  std::string prefix = "rt/robstride/";
  std::string protection = "encrypt";
  int days = 3650;
};

// robstridectl security init DIR: the CA, the signed governance and the daemon's identity.
int run_security_init(const SecurityInitOptions& options, std::ostream& out, std::ostream& err);
// robstridectl security add NAME --role ROLE: an identity with its signed permissions.
int run_security_add(const std::string& keystore, const std::string& name, const std::string& role, int days,
                     std::ostream& out, std::ostream& err);
// robstridectl security check NAME: every file of the identity, with what is wrong.
int run_security_check(const std::string& keystore, const std::string& name, std::ostream& out, std::ostream& err);
// robstridectl security xml NAME: a Cyclone DDS configuration for CYCLONEDDS_URI that secures any
// Cyclone program (print_state, ddsperf) as this identity.
int run_security_xml(const std::string& keystore, const std::string& name, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
