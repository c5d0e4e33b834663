# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets; configured with -DROBSTRIDE_FUZZ=ON and clang.
function(robstride_add_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} robstride_project_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# Frames and candump text.
robstride_add_fuzz_target(fuzz_decode robstride::protocol robstride::can)
# robstrided's YAML configuration.
robstride_add_fuzz_target(fuzz_config robstride::config)
# Client setpoints through the command check into a simulated bus loop.
robstride_add_fuzz_target(fuzz_command robstride::dds robstride::core robstride::sim)
target_include_directories(fuzz_command PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
# Setpoints, admin requests, reloads and forged frames against a simulated bus loop: the safety envelope.
robstride_add_fuzz_target(fuzz_envelope robstride::dds robstride::core robstride::sim)
target_include_directories(fuzz_envelope PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
# Two clients pushing with setpoints inside every limit: the joint's position against the overshoot bound.
robstride_add_fuzz_target(fuzz_position_envelope robstride::core robstride::sim)
target_include_directories(fuzz_position_envelope PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
