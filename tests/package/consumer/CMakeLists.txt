# SPDX-License-Identifier: MIT
# An out-of-tree project built against an installed ctex (tests/package/package_test.sh configures
# it with CMAKE_PREFIX_PATH at the install prefix), as a game's build would use it.
cmake_minimum_required(VERSION 3.20)
project(ctex_consumer LANGUAGES C CXX)

find_package(ctex 0.2 REQUIRED COMPONENTS runtime bake)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The C++ API through the static runtime, and through libctex.so (only CTEX_API symbols exported).
add_executable(cpp_static cpp_consumer.cpp)
target_link_libraries(cpp_static PRIVATE ctex::runtime)
add_executable(cpp_shared cpp_consumer.cpp)
target_link_libraries(cpp_shared PRIVATE ctex::runtime_shared)
# The C program through the CMake package: the static runtime pulls in the C++ linker itself.
add_executable(c_static c_consumer.c)
target_link_libraries(c_static PRIVATE ctex::runtime)
set_target_properties(c_static PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
# The baker library and its dependencies (found by ctexConfig.cmake).
add_executable(bake_consumer bake_consumer.cpp)
target_link_libraries(bake_consumer PRIVATE ctex::bake)
