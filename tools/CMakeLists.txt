# SPDX-License-Identifier: Apache-2.0
add_subdirectory(robstridectl)
add_subdirectory(robstride-sim)
# robstride-web needs Boost.Beast and npm; the daemon and the other tools need neither.
if(ROBSTRIDE_WEB STREQUAL "OFF")
  message(STATUS "robstride-web: not built (ROBSTRIDE_WEB=OFF)")
else()
  find_package(Boost 1.74 QUIET)
  find_program(NPM_EXECUTABLE npm)
  if(Boost_FOUND AND NPM_EXECUTABLE)
    add_subdirectory(robstride-web)
  elseif(ROBSTRIDE_WEB STREQUAL "ON")
    message(FATAL_ERROR "robstride-web (ROBSTRIDE_WEB=ON) needs Boost >= 1.74 and npm: apt-get install libboost-dev "
                        "npm (scripts/test installs them), or configure with -DROBSTRIDE_WEB=AUTO to build without it")
  else()
    message(STATUS "robstride-web: not built: it needs Boost >= 1.74 and npm (apt-get install libboost-dev npm)")
  endif()
endif()
add_subdirectory(examples)
