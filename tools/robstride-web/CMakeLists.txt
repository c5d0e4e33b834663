# SPDX-License-Identifier: Apache-2.0
# Boost.Beast (HTTP and WebSocket on Boost.Asio, header-only in Debian's libboost-dev, 1.74):
# maintained with Boost, one library for both protocols, and its own limits on header, body
# and message sizes, timeouts and keep-alive pings, which a gateway facing browsers needs.
# tools/CMakeLists.txt found Boost and npm before adding this directory.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Everything but main(), so the tests drive the same code the gateway runs.
add_library(robstride_web_gateway STATIC admission.cpp api.cpp auth_throttle.cpp backups.cpp foxglove.cpp
  foxglove_relay.cpp foxglove_session.cpp gateway.cpp jog.cpp recordings.cpp server.cpp token.cpp ws_peer.cpp)
target_include_directories(robstride_web_gateway PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robstride_web_gateway
  PUBLIC robstride::client robstride::recording Boost::headers nlohmann_json::nlohmann_json
  PRIVATE robstride::param_backup robstride::version fmt::fmt robstride_project_options)

add_executable(robstride-web main.cpp)
target_link_libraries(robstride-web PRIVATE robstride_web_gateway robstride::version robstride::cli_docs
  robstride::security CLI11::CLI11 fmt::fmt robstride_project_options)

# The dashboard: its own files, and its JavaScript dependencies from npm at build time, at the
# versions and hashes of package-lock.json (npm ci, no install scripts). The browser fetches
# nothing from anywhere but robstride-web.
set(web_deps ${PROJECT_BINARY_DIR}/web-deps)
set(web_out ${PROJECT_BINARY_DIR}/share/robstrided/web)
set(uplot_dist ${web_deps}/node_modules/uplot/dist)
add_custom_command(OUTPUT ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css
  COMMAND ${CMAKE_COMMAND} -E make_directory ${web_deps}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    ${web_deps}
  COMMAND ${NPM_EXECUTABLE} ci --prefix ${web_deps} --ignore-scripts --no-audit --no-fund --loglevel=error
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: the dashboard's JavaScript dependencies (package-lock.json)")
set(web_sources index.html dashboard.js dashboard.css plots.js)
set(web_outputs ${web_out}/vendor/uPlot.iife.min.js ${web_out}/vendor/uPlot.min.css)
foreach(file ${web_sources})
  list(APPEND web_outputs ${web_out}/${file})
  add_custom_command(OUTPUT ${web_out}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/${file} ${web_out}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/${file})
endforeach()
add_custom_command(OUTPUT ${web_out}/vendor/uPlot.iife.min.js ${web_out}/vendor/uPlot.min.css
  COMMAND ${CMAKE_COMMAND} -E make_directory ${web_out}/vendor
  COMMAND ${CMAKE_COMMAND} -E copy ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css ${web_out}/vendor
  COMMAND ${CMAKE_COMMAND} -E copy ${web_deps}/node_modules/uplot/LICENSE ${web_out}/vendor/uPlot.LICENSE
  DEPENDS ${uplot_dist}/uPlot.iife.min.js ${uplot_dist}/uPlot.min.css)
add_custom_target(robstride_web_dashboard ALL DEPENDS ${web_outputs})
add_dependencies(robstride-web robstride_web_dashboard)
