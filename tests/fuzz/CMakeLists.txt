# SPDX-License-Identifier: MIT
# The asset fuzz target (docs/FUZZING.md), asset_fuzz.cpp, built two ways:
# - asset_fuzz_replay, always: the target with a plain main (replay_main.cpp) that ctest runs over
#   the seed corpus, golden assets and hand-picked seeds, in every build (Release, sanitizers).
# - asset_fuzz, with CTEX_BUILD_FUZZERS=ON and Clang: the libFuzzer executable scripts/fuzz runs.
#   It reuses CTEX_SANITIZE for ASan/UBSan on everything and adds coverage instrumentation
#   (-fsanitize=fuzzer-no-link) to the runtime, so libFuzzer is guided by the code under test.
set(CTEX_FUZZ_SEEDS ${PROJECT_SOURCE_DIR}/tests/golden ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

add_executable(asset_fuzz_replay asset_fuzz.cpp replay_main.cpp)
target_link_libraries(asset_fuzz_replay PRIVATE ctex_runtime)
add_test(NAME asset_fuzz_replay COMMAND asset_fuzz_replay ${CTEX_FUZZ_SEEDS})
set_tests_properties(asset_fuzz_replay PROPERTIES TIMEOUT 300)

if(CTEX_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "CTEX_BUILD_FUZZERS: libFuzzer needs Clang (CXX=clang++); asset_fuzz is not "
                    "built, asset_fuzz_replay still is")
  elseif(NOT CTEX_SANITIZE)
    # Without the sanitizers a fuzzer only finds outright crashes; and instrumenting the runtime
    # for coverage needs the sanitizer runtime linked into everything else that uses it.
    message(FATAL_ERROR "CTEX_BUILD_FUZZERS needs CTEX_SANITIZE=ON (scripts/fuzz sets both)")
  else()
    target_compile_options(ctex_runtime PRIVATE -fsanitize=fuzzer-no-link)
    add_executable(asset_fuzz asset_fuzz.cpp)
    target_link_libraries(asset_fuzz PRIVATE ctex_runtime)
    target_compile_options(asset_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_options(asset_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endif()
