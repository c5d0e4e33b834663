// SPDX-License-Identifier: Apache-2.0
#include "catch_run.hpp"

int main(int argc, char** argv) { return run_catch_session(argc, argv); }
