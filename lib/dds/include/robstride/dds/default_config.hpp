// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace robstride::dds {

// Where the package installs the daemon's Cyclone DDS configuration (loopback only).
std::string installed_config_path();

// Without CYCLONEDDS_URI, points it at the installed configuration when that file exists, so
// that robstrided and its clients on the robot find each other with no environment of their
// own. Returns what it did, for the log ("" when CYCLONEDDS_URI was set or no file is there).
// Call it first in main(), before any thread or DDS participant exists.
std::string default_to_installed_config();

}  // namespace robstride::dds
