# SPDX-License-Identifier: Apache-2.0
find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's implementation is a third of the test build when compiled with
# optimisation, and nothing in it is measured: built once, without -O.
add_library(robstride_catch_impl OBJECT catch_impl.cpp)
target_link_libraries(robstride_catch_impl PUBLIC Catch2::Catch2)
target_compile_options(robstride_catch_impl PRIVATE -O0)
add_library(robstride_catch_main OBJECT catch_main.cpp)

# Every test has a label saying what it exercises, so that each CI stage runs the tests where
# it can find something (TSan: threads, process; ASan: all but browser, docs, packaging):
#   unit       one thread in one process: codecs, logic, parsers
#   threads    threads in one process: the bus thread, DDS's own, queues between them
#   process    starts robstrided or another of the project's programs
#   vcan       needs SocketCAN's vcan0 (skipped without it)
#   browser    headless Chromium
#   interface  the IDL through another vendor's generator
#   docs       man pages and completion generated from the command lines
#   packaging  the installed tree
set(ROBSTRIDE_TEST_LABELS unit threads process vcan browser interface docs packaging)

# One test executable per library; each Catch2 test case becomes a ctest test labelled LABEL.
function(robstride_add_test_binary name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL MATCHES "^(unit|threads)$")
    message(FATAL_ERROR "robstride_add_test_binary(${name}): give LABEL unit or threads, not '${ARG_LABEL}'")
  endif()
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:robstride_catch_main> $<TARGET_OBJECTS:robstride_catch_impl>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_LIBS} robstride_project_options)
  # --warn NoTests: a name ctest cannot pass through whole (one with ';') matches nothing, which
  # must fail rather than pass without running.
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS --warn NoTests PROPERTIES LABELS ${ARG_LABEL})
endfunction()

# Called last in a directory: its add_test() tests without a label start the project's
# programs, so they are "process"; a label given is checked against the list above.
# (Test names hold no ';': the directory's list of tests would split them.)
function(robstride_label_script_tests)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property("${test}" LABELS labels)
    if(NOT labels)
      set_tests_properties("${test}" PROPERTIES LABELS process)
    elseif(NOT labels IN_LIST ROBSTRIDE_TEST_LABELS)
      message(FATAL_ERROR "test '${test}' has label '${labels}', not one of: ${ROBSTRIDE_TEST_LABELS}")
    endif()
  endforeach()
endfunction()

# First: it sets ROBSTRIDE_NODE_MODULES for the tests that use the npm peers.
add_subdirectory(node)
add_subdirectory(clock)
add_subdirectory(rt)
add_subdirectory(protocol)
add_subdirectory(can)
add_subdirectory(sim)
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(dds)
add_subdirectory(security)
add_subdirectory(client)
add_subdirectory(param_backup)
add_subdirectory(mcap)
add_subdirectory(examples)
add_subdirectory(idl)
add_subdirectory(packaging)
add_subdirectory(reliability)
