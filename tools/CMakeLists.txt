# SPDX-License-Identifier: Apache-2.0
add_subdirectory(robstridectl)
add_subdirectory(robstride-sim)
add_subdirectory(robstride-web)
add_subdirectory(examples)
