# SPDX-License-Identifier: MIT
# One GoogleTest executable per *_test.cpp, mirroring runtime/ and baker/.
include(GoogleTest)
set(CTEX_SHARED_DATA ${PROJECT_SOURCE_DIR}/../shared/data)

# Build time: the tests are ~45 executables, each compiling GoogleTest's macros and templates, so
# two things keep CI short without touching what is tested. Test code (not the libraries it
# tests, which keep the build type's flags) is compiled at -O1 in optimised builds: 30 % less
# compile time, and a test's own code is assertions and loops around library calls. And one
# precompiled header per folder (GoogleTest and the standard headers every test includes) is
# shared by all of that folder's tests.
function(ctex_add_tests dir lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  set(pch_owner "")
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
    if(pch_owner STREQUAL "")
      target_precompile_headers(${name} PRIVATE
        <gtest/gtest.h> <algorithm> <cstdint> <filesystem> <fstream> <functional> <memory>
        <span> <string> <vector>)
      set(pch_owner ${name})
    else()
      target_precompile_headers(${name} REUSE_FROM ${pch_owner})
    endif()
    target_compile_definitions(${name} PRIVATE
      CTEX_SHARED_DATA="${CTEX_SHARED_DATA}"
      CTEX_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
    if(TARGET ctex-bake)
      target_compile_definitions(${name} PRIVATE CTEX_BAKE_EXE="$<TARGET_FILE:ctex-bake>")
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()

# Runtime tests link the baker to bake their fixture assets (ctex::bake::BuildAssetBytes) and the
# generated schema to craft malformed ones, so without the baker only the runtime's fuzz replay,
# the packaging checks and the samples' tests are built.
if(CTEX_BUILD_BAKER)
  ctex_add_tests(runtime "ctex_runtime;ctex_bake_tools;ctex_schema")
  ctex_add_tests(baker ctex_bake_tools)
endif()

# Runtime: the C API exercised from C (tests/runtime/c_api_test.c) on a small asset that
# make_test_asset writes first (a ctest fixture).
if(CTEX_BUILD_BAKER)
  add_executable(make_test_asset runtime/make_test_asset.cpp)
  target_link_libraries(make_test_asset PRIVATE ctex_bake ctex_schema)
  add_executable(c_api_test runtime/c_api_test.c)
  target_link_libraries(c_api_test PRIVATE ctex_runtime)
  # The runtime is C++: link with the C++ driver so its standard library comes along.
  set_target_properties(c_api_test PROPERTIES LINKER_LANGUAGE CXX)
  set(CTEX_C_API_ASSET ${CMAKE_CURRENT_BINARY_DIR}/tmp/c_api_test.ctex)
  add_test(NAME make_test_asset COMMAND make_test_asset ${CTEX_C_API_ASSET})
  set_tests_properties(make_test_asset PROPERTIES FIXTURES_SETUP ctex_c_api_asset)
  add_test(NAME c_api_test COMMAND c_api_test ${CTEX_C_API_ASSET})
  set_tests_properties(c_api_test PROPERTIES FIXTURES_REQUIRED ctex_c_api_asset TIMEOUT 120)
endif()

# The web runtime under node, against the native one (tests/web/).
add_subdirectory(web)

# The asset fuzz target and its corpus replay (docs/FUZZING.md).
add_subdirectory(fuzz)

# Packaging: header and export checks, the no-mmap MappedFile, the install (tests/package/).
add_subdirectory(package)
