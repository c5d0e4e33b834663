// SPDX-License-Identifier: Apache-2.0
// Catch2's implementation, compiled once for every test binary; each binary
// brings its own main (catch_main.cpp, or one that decides first whether to run).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "catch_run.hpp"

int run_catch_session(int argc, char** argv) { return Catch::Session().run(argc, argv); }
