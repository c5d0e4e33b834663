# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(config_tests
  SOURCES
    config_diff_test.cpp
    daemon_config_test.cpp
    sim_setup_test.cpp
  LIBS robstride::config)
target_compile_definitions(config_tests PRIVATE ROBSTRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
