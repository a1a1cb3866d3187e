# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(ctex VERSION 0.2.0 LANGUAGES C CXX)

option(CTEX_BUILD_BAKER "Build the ctex_bake library and the ctex-bake CLI" ON)
option(CTEX_BUILD_SAMPLES "Build the samples" ON)
option(CTEX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CTEX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CTEX_NATIVE_ARCH "Compile the baker for this machine's CPU (-march=native)" ON)
option(CTEX_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(CTEX_BUILD_FUZZERS "Build the libFuzzer targets (Clang, with CTEX_SANITIZE)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra)
# lld links the ~50 test and tool executables 5x faster than GNU ld (0.9 s against 0.16 s for one
# test); it changes nothing in the objects, and the installed static libraries are not linked here.
option(CTEX_USE_LLD "Link executables with lld when the compiler accepts -fuse-ld=lld" ON)
if(CTEX_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" CTEX_LINKER_ACCEPTS_LLD)
  if(CTEX_LINKER_ACCEPTS_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
if(CTEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(FlatBuffers REQUIRED)
find_package(glm REQUIRED)
# Install directories (lib, include, bin, ...) for the targets' INSTALL_INTERFACE and cmake/.
include(GNUInstallDirs)

# Before any sub-directory, so every add_test (tests/, samples/) is registered.
if(CTEX_BUILD_TESTS)
  enable_testing()
endif()

# A test that cannot run here: registered anyway, so ctest reports it as skipped with `reason`
# (never silently absent).
function(ctex_add_skipped_test name reason)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${reason}")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
endfunction()

add_subdirectory(schemas)
add_subdirectory(runtime)

if(CTEX_BUILD_BAKER)
  find_package(OpenImageIO REQUIRED)
  # Debian's OpenImageIO config names /usr/include/opencv4 as an include directory although the
  # package does not depend on OpenCV; drop it so a machine without OpenCV headers can configure.
  foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(dirs OpenImageIO::OpenImageIO ${property})
    if(dirs)
      list(FILTER dirs EXCLUDE REGEX "opencv")
      set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${dirs}")
    endif()
  endforeach()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(spectra REQUIRED)
  find_package(TinyGLTF REQUIRED)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  add_subdirectory(baker)
endif()

if(CTEX_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

if(CTEX_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(CTEX_BUILD_BENCHMARKS AND CTEX_BUILD_BAKER)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# cmake --install: headers, libctex.a and libctex.so, the baker, ctex-bake, the CMake package
# (find_package(ctex)) and pkg-config files (cmake/ctexInstall.cmake).
include(cmake/ctexInstall.cmake)
