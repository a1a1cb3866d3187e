# SPDX-License-Identifier: MIT
# The web demo (samples/web/README.md): a playable character in Phaser 3 and PixiJS 8 over the
# ctex-web package. The build bakes its asset from the built-in set into
# ${CMAKE_CURRENT_BINARY_DIR}/demo (sprite.ctex beside its atlas page); serve.mjs serves it.
# Under ctest, headless Chromium plays both pages with the LÖVE sample's key script and compares
# their logs with the LÖVE run's, then draws a made frame of the demo's asset on each
# (browser_test.mjs).
if(CTEX_WEB_SKIP OR NOT TARGET ctex-bake OR NOT TARGET ctex_web)
  if(CTEX_BUILD_TESTS)
    set(reason "${CTEX_WEB_SKIP}")
    if(NOT reason)
      set(reason "the demo bakes its asset: CTEX_BUILD_BAKER is OFF")
    endif()
    ctex_add_skipped_test(ctex_web_browser "${reason}")
  endif()
  return()
endif()

set(demo ${CMAKE_CURRENT_BINARY_DIR}/demo)
add_custom_command(OUTPUT ${demo}/sprite.ctex
  COMMAND ctex-bake synth ${demo}/frames --frames 480 --size 256x256 --quiet
  COMMAND ctex-bake bake ${demo}/frames -o ${demo}/sprite.ctex --inbetweens 4
          --inbetween-steps 24 --quiet
  DEPENDS ctex-bake
  COMMENT "ctex-bake: the web demo's asset (built-in set, 480 frames, inbetweens for 24 steps)"
  VERBATIM)
add_custom_target(ctex_web_demo_asset ALL DEPENDS ${demo}/sprite.ctex)

if(NOT CTEX_BUILD_TESTS)
  return()
endif()
find_program(CTEX_NODE node)
find_program(CTEX_CHROMIUM NAMES chromium chromium-browser)
set(browser_skip "")
if(NOT CTEX_NODE OR NOT CTEX_CHROMIUM)
  set(browser_skip "node or chromium is not installed (scripts/setup installs them)")
elseif(NOT EXISTS ${PROJECT_SOURCE_DIR}/runtime/web/node_modules/puppeteer-core)
  set(browser_skip "runtime/web/node_modules is missing: run scripts/setup (npm ci)")
else()
  get_property(love_data GLOBAL PROPERTY CTEX_LOVE_DATA)
  if(NOT love_data)
    set(browser_skip "the LÖVE run is skipped; its log is what the pages are compared with")
  endif()
endif()
if(browser_skip)
  ctex_add_skipped_test(ctex_web_browser "${browser_skip}")
  return()
endif()
# The pages play the LÖVE test's asset with its key script; its log is the native run.
add_test(NAME ctex_web_browser
         COMMAND ${CTEX_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                 --chromium ${CTEX_CHROMIUM} --package ${CTEX_WEB_PACKAGE}
                 --asset-dir ${love_data} --native-log ${love_data}/synth/log.txt
                 --golden ${PROJECT_SOURCE_DIR}/tests/golden --demo-dir ${demo}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(ctex_web_browser PROPERTIES FIXTURES_REQUIRED ctex_love_log TIMEOUT 300
                                                 RUN_SERIAL ON)
