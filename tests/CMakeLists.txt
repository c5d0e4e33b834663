# SPDX-License-Identifier: Apache-2.0
find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's implementation is a third of the test build when compiled with
# optimisation, and nothing in it is measured: built once, without -O.
add_library(robstride_catch_impl OBJECT catch_impl.cpp)
target_link_libraries(robstride_catch_impl PUBLIC Catch2::Catch2)
target_compile_options(robstride_catch_impl PRIVATE -O0)
add_library(robstride_catch_main OBJECT catch_main.cpp)

# One test executable per library; each Catch2 test case becomes a ctest test.
function(robstride_add_test_binary name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:robstride_catch_main> $<TARGET_OBJECTS:robstride_catch_impl>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_LIBS} robstride_project_options)
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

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
add_subdirectory(examples)
add_subdirectory(idl)
add_subdirectory(packaging)
add_subdirectory(reliability)
