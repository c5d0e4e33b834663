# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(can_tests LABEL threads
  SOURCES
    bus_lock_test.cpp
    error_frame_test.cpp
    frame_bits_test.cpp
    frame_text_test.cpp
    memory_bus_test.cpp
    serial_framing_test.cpp
    serial_port_test.cpp
    socketcan_open_test.cpp
  LIBS robstride::can)

# SocketCAN on vcan0: one ctest test that skips (exit 77) where there is no
# CAN, and runs for real in CI inside ../shared/vcan-vm (label "vcan").
add_executable(can_vcan_tests vcan/vcan_main.cpp vcan/socketcan_vcan_test.cpp vcan/write_shim.cpp
                              $<TARGET_OBJECTS:robstride_catch_impl>)
target_link_libraries(can_vcan_tests PRIVATE Catch2::Catch2 robstride::can robstride_project_options)
target_include_directories(can_vcan_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_options(can_vcan_tests PRIVATE -Wl,--wrap=write)
add_test(NAME "can_vcan_tests: SocketCAN on vcan0" COMMAND can_vcan_tests)
set_tests_properties("can_vcan_tests: SocketCAN on vcan0" PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)

robstride_label_script_tests()
