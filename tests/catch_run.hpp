// SPDX-License-Identifier: Apache-2.0
#pragma once

// Runs the test cases linked into this binary with Catch2's command line.
int run_catch_session(int argc, char** argv);
