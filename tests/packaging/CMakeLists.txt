# SPDX-License-Identifier: Apache-2.0
add_test(NAME "install: cmake --install into a DESTDIR, checked file by file"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_INSTALL_PREFIX}
    ${CMAKE_INSTALL_FULL_SYSCONFDIR})
