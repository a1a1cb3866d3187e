# SPDX-License-Identifier: MIT
# The LÖVE sample under ctest: bake the built-in synthetic set (and cute-girl when the shared data
# is there), play each in LÖVE inside Xvfb with the key script keys.txt through libctex.so, and
# check the log of states and the screenshot (run_test.sh). Nothing to build: main.lua loads the
# shared library through LuaJIT's FFI.
if(NOT (CTEX_BUILD_TESTS AND TARGET ctex-bake AND TARGET ctex_runtime_shared))
  return()
endif()

find_program(CTEX_LOVE love)
find_program(CTEX_XVFB_RUN xvfb-run)
find_program(CTEX_CONVERT convert)
set(love_skip "")
if(CTEX_SANITIZE)
  # LuaJIT cannot load a sanitizer-instrumented libctex.so (the sanitizer runtime must come first).
  set(love_skip "the sanitizer build's libctex.so is instrumented; the release build runs it")
elseif(NOT CTEX_LOVE OR NOT CTEX_XVFB_RUN OR NOT CTEX_CONVERT)
  set(love_skip "love, xvfb-run or ImageMagick's convert is missing (scripts/setup installs them)")
endif()
if(love_skip)
  ctex_add_skipped_test(ctex_love_synth "${love_skip}")
  return()
endif()

set(love_dir ${CMAKE_CURRENT_BINARY_DIR}/love-data)
set(love_run bash ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME ctex_love_synth_frames COMMAND ctex-bake synth ${love_dir}/frames --frames 160 --quiet)
add_test(NAME ctex_love_synth_bake
         COMMAND ctex-bake bake ${love_dir}/frames -o ${love_dir}/sprite.ctex --quiet)
set_tests_properties(ctex_love_synth_frames PROPERTIES FIXTURES_SETUP ctex_love_frames)
set_tests_properties(ctex_love_synth_bake PROPERTIES FIXTURES_REQUIRED ctex_love_frames
                                                     FIXTURES_SETUP ctex_love_asset)
# The synthetic set has no Idle or Run clip: idle wanders in wave, run is walk played faster.
add_test(NAME ctex_love_synth
         COMMAND ${love_run} ${love_dir}/sprite.ctex $<TARGET_FILE:ctex_runtime_shared>
                 ${CMAKE_CURRENT_SOURCE_DIR}/keys.txt ${love_dir}/synth wave walk - jump)
# Its log is the native run the web demo's pages are compared with (samples/web, fixture
# ctex_love_log, the folder in the global property CTEX_LOVE_DATA).
set_tests_properties(ctex_love_synth PROPERTIES FIXTURES_REQUIRED ctex_love_asset
                                                FIXTURES_SETUP ctex_love_log TIMEOUT 300)
set_property(GLOBAL PROPERTY CTEX_LOVE_DATA ${love_dir})
# The same frames with made frames (inbetweens) for a few steps: the sample reads their records
# back through its ffi.cdef and makes their quads from the atlas (a few seconds).
add_test(NAME ctex_love_synth_bake_made
         COMMAND ctex-bake bake ${love_dir}/frames -o ${love_dir}/made/sprite.ctex --inbetweens 4
                 --inbetween-steps 16 --quiet)
set_tests_properties(ctex_love_synth_bake_made PROPERTIES FIXTURES_REQUIRED ctex_love_frames
                                                          FIXTURES_SETUP ctex_love_made TIMEOUT 300)
add_test(NAME ctex_love_synth_made
         COMMAND ${love_run} ${love_dir}/made/sprite.ctex $<TARGET_FILE:ctex_runtime_shared>
                 ${CMAKE_CURRENT_SOURCE_DIR}/keys.txt ${love_dir}/made/run wave walk - jump made)
set_tests_properties(ctex_love_synth_made PROPERTIES FIXTURES_REQUIRED ctex_love_made TIMEOUT 300)

set(love_girl ${PROJECT_SOURCE_DIR}/../shared/data/sprites/cute-girl/frames)
if(EXISTS ${love_girl})
  add_test(NAME ctex_love_girl_bake
           COMMAND ctex-bake bake ${love_girl} -o ${love_dir}/girl/girl.ctex --quiet)
  set_tests_properties(ctex_love_girl_bake PROPERTIES FIXTURES_SETUP ctex_love_girl TIMEOUT 600)
  add_test(NAME ctex_love_girl
           COMMAND ${love_run} ${love_dir}/girl/girl.ctex $<TARGET_FILE:ctex_runtime_shared>
                   ${CMAKE_CURRENT_SOURCE_DIR}/keys.txt ${love_dir}/girl/run Idle Walk Run Jump)
  set_tests_properties(ctex_love_girl PROPERTIES FIXTURES_REQUIRED ctex_love_girl TIMEOUT 300)
endif()
