# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(core_tests LABEL threads
  SOURCES
    admin_plan_test.cpp
    admin_queues_test.cpp
    admin_test.cpp
    bus_budget_test.cpp
    bus_loop_test.cpp
    bus_thread_test.cpp
    estop_test.cpp
    frame_guard_test.cpp
    golden_trace_test.cpp
    torque_envelope_test.cpp
    cycle_test.cpp
    duplicate_id_watch_test.cpp
    enum_tables_test.cpp
    feedback_trust_test.cpp
    lateness_stats_test.cpp
    limits_test.cpp
    mit_protocol_test.cpp
    mode_switch_test.cpp
    motor_state_test.cpp
    param_audit_test.cpp
    position_watch_test.cpp
    safety_envelope_test.cpp
    set_id_spoof_test.cpp
    realtime_test.cpp
    reply_gather_test.cpp
    schedule_test.cpp
    trigger_test.cpp
  LIBS robstride::core robstride::sim)
# On the one file that reads it: a path in every file's flags makes ccache miss in another clone.
set_source_files_properties(golden_trace_test.cpp PROPERTIES
  COMPILE_DEFINITIONS ROBSTRIDE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")

# Its own binary: it replaces the global operator new to count allocations.
# Not under TSan: clang's TSan runtime defines operator new itself, and the
# count means nothing under a sanitizer's own allocator anyway.
if(NOT ROBSTRIDE_SANITIZE STREQUAL "thread")
  robstride_add_test_binary(core_allocation_tests LABEL threads
    SOURCES bus_loop_allocation_test.cpp
    LIBS robstride::core robstride::sim)
endif()
