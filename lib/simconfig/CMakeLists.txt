find_package(yaml-cpp REQUIRED)

# The YAML description of a simulated bus and its motors (robstride-sim's
# --config, and the daemon's sim buses). The simulator itself knows no YAML.
add_library(robstride_simconfig src/sim_config.cpp)
add_library(robstride::simconfig ALIAS robstride_simconfig)
target_include_directories(robstride_simconfig PUBLIC include)
target_link_libraries(robstride_simconfig PUBLIC robstride::sim PRIVATE yaml-cpp fmt::fmt robstride_project_options)
