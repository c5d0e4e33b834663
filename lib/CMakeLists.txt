add_subdirectory(clock)
add_subdirectory(protocol)
add_subdirectory(can)
