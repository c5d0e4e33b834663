add_subdirectory(robstridectl)
add_subdirectory(robstride-sim)
add_subdirectory(examples)
