// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

namespace robstride::dds {

// Where the package installs the daemon's Cyclone DDS configuration (loopback only).
std::string installed_config_path();

// Without CYCLONEDDS_URI, points it at the installed configuration when that file exists, so
// that robstrided and its clients on the robot find each other with no environment of their
// own. Returns what it did, for the log ("" when CYCLONEDDS_URI was set or no file is there).
// Call it first in main(), before any thread or DDS participant exists.
std::string default_to_installed_config();

// The receive limits robstrided applies on top of any configuration, as a CYCLONEDDS_URI
// fragment: no peer can make it reassemble a sample larger than its own largest (the parameters
// topic's, 412 KiB at 128 motors), nor hold more than a few in reassembly per writer.
std::string_view sample_limits_fragment() noexcept;
// Appends sample_limits_fragment() to CYCLONEDDS_URI (later settings win), or sets it to that
// alone. Call after default_to_installed_config(), before any thread or participant exists.
void apply_sample_limits();

}  // namespace robstride::dds
