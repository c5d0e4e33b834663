# The DDS adapter: the only code that calls dds_*. A thin RAII layer over the
# Cyclone C API (entity.hpp) and the bridge between the IDL topics and the
# control core's mailboxes, queues and snapshots.
add_library(robstride_dds
  src/bridge.cpp
  src/command_check.cpp
  src/daemon_identity.cpp
  src/entity.cpp
  src/request_scheduler.cpp
  src/writer_sequences.cpp)
add_library(robstride::dds ALIAS robstride_dds)
target_include_directories(robstride_dds PUBLIC include)
target_link_libraries(robstride_dds PUBLIC robstride::msgs robstride::core robstride::clock
  PRIVATE fmt::fmt robstride_project_options)
