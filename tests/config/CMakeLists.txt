# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(config_tests LABEL unit
  SOURCES
    config_diff_test.cpp
    daemon_config_test.cpp
    sim_setup_test.cpp
  LIBS robstride::config)
# Paths on the files that read them only: a path in the flags makes ccache miss in another clone.
set_source_files_properties(daemon_config_test.cpp sim_setup_test.cpp PROPERTIES
  COMPILE_DEFINITIONS ROBSTRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
