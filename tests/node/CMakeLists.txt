# SPDX-License-Identifier: Apache-2.0
# The JavaScript the tests use as independent peers (@mcap/core, the ROS 2 CDR decoders), from npm
# at the versions and hashes of package-lock.json (npm ci, no install scripts), into the build
# tree. Without npm the tests that need them skip, saying so (CI requires them).
find_program(NPM_EXECUTABLE npm)
set(node_deps ${PROJECT_BINARY_DIR}/test-node-deps)
if(NPM_EXECUTABLE)
  add_custom_command(OUTPUT ${node_deps}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${node_deps}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
      ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${node_deps}
    COMMAND ${NPM_EXECUTABLE} ci --prefix ${node_deps} --ignore-scripts --no-audit --no-fund --loglevel=error
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "npm ci: the tests' JavaScript peers (tests/node/package-lock.json)")
  add_custom_target(robstride_test_node_deps ALL DEPENDS ${node_deps}/node_modules/.package-lock.json)
endif()
set(ROBSTRIDE_NODE_MODULES ${node_deps}/node_modules PARENT_SCOPE)
