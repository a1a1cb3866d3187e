# SPDX-License-Identifier: MIT
# The web runtime under node (node_test.mjs): the package built by runtime/web against the native
# runtime (script_native, over the C API) on an asset of the built-in set, and on the same set
# baked with made frames (inbetweens). Skipped, with the
# reason, where there is no web build (no emscripten, the sanitizer build) or no node.
find_program(CTEX_NODE node)
set(web_skip "${CTEX_WEB_SKIP}")
if(NOT web_skip AND NOT CTEX_NODE)
  set(web_skip "node is not installed (scripts/setup installs nodejs)")
endif()
if(NOT web_skip AND NOT TARGET ctex-bake)
  set(web_skip "the web tests bake their asset: CTEX_BUILD_BAKER is OFF")
endif()
if(web_skip)
  ctex_add_skipped_test(ctex_web_node "${web_skip}")
  return()
endif()

# The hand-written typings, type-checked against a consumer (runtime/web/test/typings.ts) with
# the lockfile's TypeScript.
set(web_tsc ${PROJECT_SOURCE_DIR}/runtime/web/node_modules/typescript/bin/tsc)
if(EXISTS ${web_tsc})
  add_test(NAME ctex_web_typings
           COMMAND ${CTEX_NODE} ${web_tsc} -p ${PROJECT_SOURCE_DIR}/runtime/web/tsconfig.json)
else()
  ctex_add_skipped_test(ctex_web_typings
                        "runtime/web/node_modules is missing: run scripts/setup (npm ci)")
endif()

add_executable(script_native script_native.c)
target_link_libraries(script_native PRIVATE ctex_runtime)
set_target_properties(script_native PROPERTIES LINKER_LANGUAGE CXX)

set(web_data ${CMAKE_CURRENT_BINARY_DIR}/data)
add_test(NAME ctex_web_frames COMMAND ctex-bake synth ${web_data}/frames --frames 160 --quiet)
add_test(NAME ctex_web_bake COMMAND ctex-bake bake ${web_data}/frames -o ${web_data}/sprite.ctex
                                    --quiet)
set_tests_properties(ctex_web_frames PROPERTIES FIXTURES_SETUP ctex_web_frames)
set_tests_properties(ctex_web_bake PROPERTIES FIXTURES_REQUIRED ctex_web_frames
                                              FIXTURES_SETUP ctex_web_asset)
# The same frames with made frames (inbetweens) for a few of the costliest steps: ~10 s on two
# cores (every costly step, --inbetween-steps 256, takes minutes).
add_test(NAME ctex_web_bake_made
         COMMAND ctex-bake bake ${web_data}/frames -o ${web_data}/made/sprite.ctex --inbetweens 4
                 --inbetween-steps 16 --quiet)
set_tests_properties(ctex_web_bake_made PROPERTIES FIXTURES_REQUIRED ctex_web_frames
                                                   FIXTURES_SETUP ctex_web_asset TIMEOUT 300)
add_test(NAME ctex_web_node
         COMMAND ${CTEX_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/node_test.mjs)
set_tests_properties(ctex_web_node PROPERTIES
  FIXTURES_REQUIRED ctex_web_asset TIMEOUT 300
  ENVIRONMENT "CTEX_WEB_PACKAGE=${CTEX_WEB_PACKAGE};CTEX_WEB_ASSET=${web_data}/sprite.ctex;CTEX_WEB_MADE_ASSET=${web_data}/made/sprite.ctex;CTEX_WEB_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/script.txt;CTEX_SCRIPT_NATIVE=$<TARGET_FILE:script_native>;CTEX_WEB_TMP=${web_data}/tmp;CTEX_GOLDEN=${PROJECT_SOURCE_DIR}/tests/golden")
