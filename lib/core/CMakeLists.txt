# SPDX-License-Identifier: Apache-2.0
# The control core: per-bus real-time loops, per-motor state machines, limits,
# watchdogs and admin operations. Configured by plain structs; knows nothing
# of YAML or DDS.
add_library(robstride_core
  src/admin.cpp
  src/admin_engine.cpp
  src/admin_plan.cpp
  src/admin_urgent.cpp
  src/bus_handles.cpp
  src/bus_budget.cpp
  src/bus_loop.cpp
  src/bus_thread.cpp
  src/fault_point.cpp
  src/feedback_trust.cpp
  src/flash_guard.cpp
  src/frame_guard.cpp
  src/limits.cpp
  src/motor_channel.cpp
  src/motor_event.cpp
  src/motor_frames.cpp
  src/motor_timing.cpp
  src/param_audit.cpp
  src/param_policy.cpp
  src/position_watch.cpp
  src/reply_gather.cpp
  src/realtime.cpp
  src/scan_run.cpp
  src/schedule.cpp
  src/settings.cpp
  src/setup_schedule.cpp)
robstride_sdk_library(robstride_core)
find_package(Threads REQUIRED)
target_link_libraries(robstride_core PUBLIC robstride::protocol robstride::can robstride::clock robstride::rt Threads::Threads
  PRIVATE fmt::fmt $<BUILD_INTERFACE:robstride_project_options>)
