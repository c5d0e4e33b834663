# SPDX-License-Identifier: Apache-2.0
# What `cmake --install` and the .deb put where. Configure with
# -DCMAKE_INSTALL_PREFIX=/usr (scripts/test does) for the Debian layout:
# /usr/bin, /usr/lib/systemd/system, /etc/robstrided, /usr/share/robstrided.
include(GNUInstallDirs)

# robstride-web is in only when it is built (ROBSTRIDE_WEB): its program, unit, dashboard and manual.
set(programs robstrided robstridectl robstride-sim)
if(TARGET robstride-web)
  list(APPEND programs robstride-web)
endif()
install(TARGETS ${programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The units name the installed paths.
set(services robstrided.service)
if(TARGET robstride-web)
  list(APPEND services robstride-web.service)
endif()
foreach(service ${services})
  file(READ ${PROJECT_SOURCE_DIR}/systemd/${service} unit)
  string(REPLACE "/usr/bin/" "${CMAKE_INSTALL_FULL_BINDIR}/" unit "${unit}")
  string(REPLACE "/etc/robstrided/" "${CMAKE_INSTALL_FULL_SYSCONFDIR}/robstrided/" unit "${unit}")
  file(WRITE ${PROJECT_BINARY_DIR}/systemd/${service} "${unit}")
  install(FILES ${PROJECT_BINARY_DIR}/systemd/${service} DESTINATION lib/systemd/system)
endforeach()

# Example configurations, never over an edited one (the .deb marks them conffiles).
set(ROBSTRIDED_CONFIG_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/robstrided)
foreach(example robstrided.yaml cyclonedds.xml fastdds-loopback.xml)
  install(CODE "
    set(target \"\$ENV{DESTDIR}${ROBSTRIDED_CONFIG_DIR}/${example}\")
    if(EXISTS \"\${target}\")
      message(STATUS \"Kept (edited?): \${target}\")
    else()
      file(INSTALL \"${PROJECT_SOURCE_DIR}/config/${example}\" DESTINATION \"${ROBSTRIDED_CONFIG_DIR}\")
    endif()")
endforeach()

set(share ${CMAKE_INSTALL_DATADIR}/robstrided)
install(FILES idl/robstride_msgs.idl DESTINATION ${share}/idl)
install(DIRECTORY idl/ros2/robstride_msgs DESTINATION ${share}/ros2)
install(FILES config/robstrided.yaml config/sim.yaml config/sim-motors.yaml config/secure.yaml config/cyclonedds.xml
  config/fastdds-loopback.xml systemd/80-can.network DESTINATION ${share}/examples)
if(TARGET robstride-web)
  # With the documentation, as an example to read and run with python3 (not a program on PATH).
  install(FILES tools/examples/web_client.py DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
  # The dashboard robstride-web serves (from BINDIR/../share/robstrided/web), npm's files included.
  install(DIRECTORY ${PROJECT_BINARY_DIR}/share/robstrided/web DESTINATION ${share})
  # For Foxglove (Import layout): on robstride-web's live connection and on recordings alike.
  install(FILES tools/robstride-web/foxglove-layout.json DESTINATION ${share})
endif()
install(FILES packaging/deb/lintian-overrides DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides RENAME robstrided)
install(FILES README.md docs/bring-up.md docs/safety.md docs/dds-interface.md docs/security.md docs/web.md
  packaging/deb/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Whoever publishes a package signs it: the repository holds no one's address, so a release build
# names its maintainer (cmake -DROBSTRIDE_MAINTAINER="Name <address>"); the default marks a local build.
set(ROBSTRIDE_MAINTAINER "robstrided local build <root@localhost>" CACHE STRING
  "The .deb's Maintainer and the changelog's signer, as 'Name <address>'")
if(NOT ROBSTRIDE_MAINTAINER MATCHES "^[^<>]+ <[^<>@ ]+@[^<>@ ]+>$")
  message(FATAL_ERROR "ROBSTRIDE_MAINTAINER is '${ROBSTRIDE_MAINTAINER}'; give it as 'Name <address>'")
endif()
configure_file(${PROJECT_SOURCE_DIR}/packaging/deb/changelog.in ${PROJECT_BINARY_DIR}/changelog @ONLY)
# Debian keeps a package's changelog compressed, with no timestamp (-n) so builds are reproducible.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/changelog.gz
  COMMAND gzip -9nc ${PROJECT_BINARY_DIR}/changelog > ${PROJECT_BINARY_DIR}/changelog.gz
  DEPENDS ${PROJECT_BINARY_DIR}/changelog)
add_custom_target(debian_changelog ALL DEPENDS ${PROJECT_BINARY_DIR}/changelog.gz)
install(FILES ${PROJECT_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Manual pages and bash completion, printed by the programs from their own command lines: never
# written twice, never out of date.
set(generated ${PROJECT_BINARY_DIR}/share)
set(man1_pages ${generated}/robstridectl.1.gz ${generated}/robstride-sim.1.gz)
set(man_commands
  COMMAND sh -c "$<TARGET_FILE:robstridectl> man | gzip -9n > ${generated}/robstridectl.1.gz"
  COMMAND sh -c "$<TARGET_FILE:robstride-sim> --man-page | gzip -9n > ${generated}/robstride-sim.1.gz")
if(TARGET robstride-web)
  list(APPEND man1_pages ${generated}/robstride-web.1.gz)
  list(APPEND man_commands COMMAND sh -c "$<TARGET_FILE:robstride-web> --man-page | gzip -9n > ${generated}/robstride-web.1.gz")
endif()
add_custom_command(
  OUTPUT ${man1_pages} ${generated}/robstrided.8.gz ${generated}/robstridectl.bash
  COMMAND ${CMAKE_COMMAND} -E make_directory ${generated}
  ${man_commands}
  COMMAND sh -c "$<TARGET_FILE:robstrided> --man-page | gzip -9n > ${generated}/robstrided.8.gz"
  COMMAND sh -c "$<TARGET_FILE:robstridectl> completion bash > ${generated}/robstridectl.bash"
  DEPENDS ${programs}
  VERBATIM)
add_custom_target(cli_docs ALL DEPENDS ${man1_pages} ${generated}/robstrided.8.gz ${generated}/robstridectl.bash)
install(FILES ${man1_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${generated}/robstrided.8.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man8)
install(FILES ${generated}/robstridectl.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME robstridectl)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME robstrided)
set(CPACK_PACKAGE_VENDOR "robstrided developers")
set(CPACK_PACKAGE_CONTACT "${ROBSTRIDE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time control daemon for RobStride actuators over SocketCAN and DDS")
# Debian's extended description: lines of at most 80 characters.
set(CPACK_PACKAGE_DESCRIPTION "robstrided owns a SocketCAN bus, runs a fixed-rate command/feedback loop
 for every RobStride motor (RS-00 to RS-06, EL-05, CyberGear) and talks to
 the robot through Cyclone DDS topics. robstridectl is its admin tool;
 robstride-web serves a live dashboard and a WebSocket/JSON API;
 robstride-sim simulates motors on a CAN interface.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# The shared libraries' Debian packages, found by dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# adduser for postinst (prerm's deb-systemd-invoke is in init-system-helpers, an essential package).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
# can-utils to watch the bus; python3-websockets for the example client of robstride-web's API.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils, python3-websockets")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/packaging/deb/conffiles
  ${PROJECT_SOURCE_DIR}/packaging/deb/postinst
  ${PROJECT_SOURCE_DIR}/packaging/deb/prerm
  ${PROJECT_SOURCE_DIR}/packaging/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
