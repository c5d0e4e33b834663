find_package(fmt REQUIRED)

# CAN transport. For now: frames as text (candump / cansend forms).
add_library(robstride_can
  src/frame_text.cpp)
add_library(robstride::can ALIAS robstride_can)
target_include_directories(robstride_can PUBLIC include)
target_link_libraries(robstride_can PUBLIC robstride::protocol fmt::fmt PRIVATE robstride_project_options)
