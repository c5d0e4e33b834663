# SPDX-License-Identifier: Apache-2.0
# The DDS adapter: the only code that calls dds_*. A thin RAII layer over the
# Cyclone C API (entity.hpp) and the bridge between the IDL topics and the
# control core's mailboxes, queues and snapshots.
add_library(robstride_dds
  src/access_policy.cpp
  src/bridge.cpp
  src/hand_off.cpp
  src/intake.cpp
  src/parameter_cache.cpp
  src/publisher.cpp
  src/to_idl.cpp
  src/command_check.cpp
  src/cyclone_log.cpp
  src/daemon_identity.cpp
  src/default_config.cpp
  src/entity.cpp
  src/own_requests.cpp
  src/process_stamp.cpp
  src/request_scheduler.cpp
  src/security_files.cpp
  src/state_rate_cap.cpp
  src/writer_sequences.cpp)
robstride_sdk_library(robstride_dds)
target_link_libraries(robstride_dds PUBLIC robstride::msgs robstride::core robstride::clock
  PRIVATE fmt::fmt $<BUILD_INTERFACE:robstride_project_options>)

# Cyclone's builtin DDS Security plugins, loaded by full path (see security_files.hpp).
find_path(ROBSTRIDE_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
  NO_DEFAULT_PATH)
if(NOT ROBSTRIDE_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) were not found; "
    "install libddsc0debian (Debian) or set ROBSTRIDE_DDS_SECURITY_PLUGIN_DIR")
endif()
include(GNUInstallDirs)
target_compile_definitions(robstride_dds PRIVATE
  ROBSTRIDE_DDS_SECURITY_PLUGIN_DIR="${ROBSTRIDE_DDS_SECURITY_PLUGIN_DIR}"
  ROBSTRIDE_INSTALLED_CYCLONEDDS_XML="${CMAKE_INSTALL_FULL_SYSCONFDIR}/robstrided/cyclonedds.xml")
