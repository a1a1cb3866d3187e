# SPDX-License-Identifier: MIT
# Samples arrive with the runtime (ctex-play) and the viewer; each runs headless under ctest.
add_executable(ctex-play play/main.cpp)
target_link_libraries(ctex-play PRIVATE ctex_runtime)

# Under ctest: bake the built-in synthetic set, then play a default tour and a given route on it,
# and refuse a file that is not an asset with its status message and exit code 1.
if(CTEX_BUILD_TESTS AND TARGET ctex-bake)
  set(play_dir ${CMAKE_CURRENT_BINARY_DIR}/play-data)
  add_test(NAME ctex_play_synth
           COMMAND ctex-bake synth ${play_dir}/frames --frames 160 --quiet)
  add_test(NAME ctex_play_bake
           COMMAND ctex-bake bake ${play_dir}/frames -o ${play_dir}/sprite.ctex --quiet)
  set_tests_properties(ctex_play_synth PROPERTIES FIXTURES_SETUP ctex_play_frames)
  set_tests_properties(ctex_play_bake PROPERTIES FIXTURES_REQUIRED ctex_play_frames
                                                 FIXTURES_SETUP ctex_play_asset)
  add_test(NAME ctex_play_tour
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:ctex-play>;${play_dir}/sprite.ctex"
                   -DEXIT=0 "-DREGEX=arrived\\(0\\)" -P ${CMAKE_CURRENT_SOURCE_DIR}/play/expect.cmake)
  add_test(NAME ctex_play_route
           COMMAND ${CMAKE_COMMAND}
                   "-DCOMMAND=$<TARGET_FILE:ctex-play>;${play_dir}/sprite.ctex;3;25;7;30;12;2;--extract;--loop"
                   -DEXIT=0 "-DREGEX=arrived\\(2\\)" -P ${CMAKE_CURRENT_SOURCE_DIR}/play/expect.cmake)
  set_tests_properties(ctex_play_tour ctex_play_route PROPERTIES FIXTURES_REQUIRED ctex_play_asset)
  add_test(NAME ctex_play_bad_asset
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:ctex-play>;${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt"
                   -DEXIT=1 "-DREGEX=not a \\.ctex asset" -P ${CMAKE_CURRENT_SOURCE_DIR}/play/expect.cmake)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
# The LÖVE 11 sample: Lua over libctex.so (LuaJIT's FFI); played in Xvfb under ctest.
add_subdirectory(love)
# The web demo (Phaser and PixiJS pages over ctex-web), played in headless Chromium under ctest.
add_subdirectory(web)
