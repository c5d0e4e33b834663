find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(robstride_catch_main OBJECT catch_main.cpp)
target_link_libraries(robstride_catch_main PUBLIC Catch2::Catch2)

# One test executable per library; each Catch2 test case becomes a ctest test.
function(robstride_add_test_binary name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:robstride_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_LIBS} robstride_project_options)
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

add_subdirectory(protocol)
add_subdirectory(can)
add_subdirectory(sim)
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(dds)
add_subdirectory(examples)
add_subdirectory(idl)
