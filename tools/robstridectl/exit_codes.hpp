// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace robstridectl {

// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitMotorError = 1;     // the daemon answered no: unknown motor, rejected, timeout, motor error
inline constexpr int kExitUsage = 2;          // the command line itself is wrong: nothing was asked of anyone
inline constexpr int kExitNoDaemon = 3;       // no daemon answered on this domain and prefix
inline constexpr int kExitInterrupted = 130;  // SIGINT or SIGTERM, after the motor was disabled

}  // namespace robstridectl
