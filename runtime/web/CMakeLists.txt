# SPDX-License-Identifier: MIT
# The web runtime: the same runtime/ sources compiled by Debian's emscripten (emcc 3.1.6) into one
# .wasm and an ES module, and the npm package around them (docs/ENGINES.md, "Web"). Built as part
# of the native build when emcc is found (never in the sanitizer build), into
#   ${CMAKE_BINARY_DIR}/runtime/web/package/   the npm package: ctex.js, phaser.js, pixi.js, their
#                                              .d.ts, ctex_wasm.mjs + ctex_wasm.wasm, package.json
# The JS side only marshals: every verb is a call of the C API (include/ctex/ctex.h).
option(CTEX_BUILD_WEB "Build the WebAssembly runtime and its npm package when emcc is found" ON)
# CTEX_WEB_PACKAGE and CTEX_WEB_SKIP (why there is no web build, "" when there is one) are read
# by tests/web and samples/web.
set(CTEX_WEB_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/package CACHE INTERNAL "")
set(CTEX_WEB_SKIP "" CACHE INTERNAL "")
if(NOT CTEX_BUILD_WEB)
  set(CTEX_WEB_SKIP "CTEX_BUILD_WEB is OFF" CACHE INTERNAL "")
  return()
endif()
if(CTEX_SANITIZE)
  set(CTEX_WEB_SKIP "the sanitizer build does not build the web runtime; the release build does"
      CACHE INTERNAL "")
  return()
endif()
find_program(CTEX_EMCC emcc)
find_program(CTEX_EMXX em++)
if(NOT CTEX_EMCC OR NOT CTEX_EMXX)
  set(CTEX_WEB_SKIP "emscripten (emcc) is not installed: scripts/setup installs it" CACHE INTERNAL "")
  return()
endif()

# FlatBuffers and GLM are header-only for the runtime. Their folders are linked into one include
# folder of the build: -I/usr/include would give emcc the host's C library headers.
find_path(CTEX_WEB_FLATBUFFERS_DIR flatbuffers/flatbuffers.h REQUIRED)
find_path(CTEX_WEB_GLM_DIR glm/glm.hpp REQUIRED)
set(web_include ${CMAKE_CURRENT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${web_include})
file(CREATE_LINK ${CTEX_WEB_FLATBUFFERS_DIR}/flatbuffers ${web_include}/flatbuffers SYMBOLIC)
file(CREATE_LINK ${CTEX_WEB_GLM_DIR}/glm ${web_include}/glm SYMBOLIC)

# Every CTEX_API function of ctex.h is exported, so the list never drifts from the header.
file(STRINGS ${PROJECT_SOURCE_DIR}/include/ctex/ctex.h api_lines REGEX "^CTEX_API ")
set(exports "_malloc" "_free" "_ctex_web_layout")
foreach(line ${api_lines})
  if(line MATCHES "(ctex_[a-z0-9_]+)\\(")
    list(APPEND exports "_${CMAKE_MATCH_1}")
  endif()
endforeach()
list(JOIN exports "\",\"" exports_json)
set(exports_file ${CMAKE_CURRENT_BINARY_DIR}/exports.json)
file(WRITE ${exports_file}.in "[\"${exports_json}\"]\n")
configure_file(${exports_file}.in ${exports_file} COPYONLY)

# Emscripten 3.1.6's JS optimiser needs Debian's node modules (acorn) on NODE_PATH.
set(em_env ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
set(em_flags -O3 -DNDEBUG -Wall -Wextra -fno-exceptions -fno-rtti -DCTEX_NO_MMAP=1
    -DCTEX_VERSION_STRING="${PROJECT_VERSION}" -I${PROJECT_SOURCE_DIR}/include
    -I${CMAKE_BINARY_DIR}/schemas/generated -I${web_include})

file(GLOB runtime_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/runtime/*.cpp)
file(GLOB runtime_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/ctex/*.h
     ${PROJECT_SOURCE_DIR}/runtime/*.h)
set(objects)
foreach(source ${runtime_sources} ${CMAKE_CURRENT_SOURCE_DIR}/layout.c)
  get_filename_component(stem ${source} NAME_WE)
  set(object ${CMAKE_CURRENT_BINARY_DIR}/obj/${stem}.o)
  if(source MATCHES "\\.c$")
    set(compiler ${CTEX_EMCC})
    set(standard -std=c11)
  else()
    set(compiler ${CTEX_EMXX})
    set(standard -std=c++20)
  endif()
  add_custom_command(OUTPUT ${object}
    COMMAND ${em_env} ${compiler} ${standard} ${em_flags} -c ${source} -o ${object}
    DEPENDS ${source} ${runtime_headers} ctex_schema_headers
    COMMENT "emcc ${stem}"
    VERBATIM)
  list(APPEND objects ${object})
endforeach()

set(wasm_module ${CTEX_WEB_PACKAGE}/ctex_wasm.mjs)
set(wasm_binary ${CTEX_WEB_PACKAGE}/ctex_wasm.wasm)
# One ES module (a factory, MODULARIZE) and one .wasm. ENVIRONMENT=web,worker: the generated
# loader's node branch uses __dirname, which ES modules lack; under node, ctex.js reads the .wasm
# itself and hands it over as wasmBinary. No file system (assets come in as bytes); memory grows
# for large assets, and a failed allocation returns null (CTEX_OUT_OF_MEMORY), never aborts.
# -lexports.js keeps the wasm export names unminified, so ctex.js calls the raw exports
# (module.asm.ctex_*) without emscripten's per-call wrappers.
add_custom_command(OUTPUT ${wasm_module} ${wasm_binary}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CTEX_WEB_PACKAGE}
  COMMAND ${em_env} ${CTEX_EMXX} -O3 ${objects} -o ${wasm_module}
          -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createCtexWasm
          -sENVIRONMENT=web,worker -sFILESYSTEM=0 -sALLOW_MEMORY_GROWTH=1 -sABORTING_MALLOC=0
          -sMALLOC=emmalloc -sINITIAL_MEMORY=4194304 -sTOTAL_STACK=262144
          -sEXPORTED_FUNCTIONS=@${exports_file} -lexports.js
  DEPENDS ${objects} ${exports_file}
  COMMENT "emcc: linking ctex_wasm.wasm"
  VERBATIM)

# The package: the hand-written JS and typings beside the wasm.
set(package_files ctex.js ctex.d.ts phaser.js phaser.d.ts pixi.js pixi.d.ts)
set(package_outputs)
foreach(file ${package_files})
  add_custom_command(OUTPUT ${CTEX_WEB_PACKAGE}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/src/${file}
            ${CTEX_WEB_PACKAGE}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${file}
    VERBATIM)
  list(APPEND package_outputs ${CTEX_WEB_PACKAGE}/${file})
endforeach()
foreach(file package.json README.md)
  add_custom_command(OUTPUT ${CTEX_WEB_PACKAGE}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${CTEX_WEB_PACKAGE}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file}
    VERBATIM)
  list(APPEND package_outputs ${CTEX_WEB_PACKAGE}/${file})
endforeach()
add_custom_target(ctex_web ALL DEPENDS ${wasm_module} ${wasm_binary} ${package_outputs})
