# SPDX-License-Identifier: MIT
# ctex-viewer: SDL2 + OpenGL 3.3 core + Dear ImGui (Debian's libimgui-dev: libimgui.a, with the
# SDL2 and OpenGL3 backends shipped as sources under its doc folder, compiled in here). Skipped
# with a message when any of them, or the baker (for frames and figures), is missing.
set(CTEX_IMGUI_BACKENDS "/usr/share/doc/libimgui-dev/examples/backends" CACHE PATH
    "Folder holding imgui_impl_sdl.cpp and imgui_impl_opengl3.cpp")
find_package(SDL2 QUIET)
find_package(OpenGL QUIET)
find_path(CTEX_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui)
find_library(CTEX_IMGUI_LIBRARY imgui)
find_library(CTEX_STB_LIBRARY stb)

set(missing "")
if(NOT TARGET ctex_bake)
  list(APPEND missing "the baker (CTEX_BUILD_BAKER)")
endif()
if(NOT TARGET SDL2::SDL2)
  list(APPEND missing "SDL2 (libsdl2-dev)")
endif()
if(NOT TARGET OpenGL::GL)
  list(APPEND missing "OpenGL (libgl-dev)")
endif()
if(NOT CTEX_IMGUI_INCLUDE OR NOT CTEX_IMGUI_LIBRARY OR NOT CTEX_STB_LIBRARY
   OR NOT EXISTS "${CTEX_IMGUI_BACKENDS}/imgui_impl_sdl.cpp"
   OR NOT EXISTS "${CTEX_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp")
  list(APPEND missing "Dear ImGui (libimgui-dev)")
endif()
if(missing)
  message(STATUS "ctex-viewer skipped: missing ${missing} (scripts/setup installs them)")
  return()
endif()

set(backends ${CTEX_IMGUI_BACKENDS}/imgui_impl_sdl.cpp ${CTEX_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
# Not our code: build the backends without our warnings.
set_source_files_properties(${backends} PROPERTIES COMPILE_OPTIONS "-w")
if(CTEX_SANITIZE)
  # Debian's ImGui 1.86 GL loader declares `GL3WglProc ptr[53]` in a union with a struct of 54
  # function pointers and fills 54 entries: in bounds of the union, but UBSan's bounds check
  # stops there. Not our code; skip that one check for that one file.
  set_source_files_properties(${CTEX_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES
                              COMPILE_OPTIONS "-w;-fno-sanitize=bounds")
endif()
add_executable(ctex-viewer main.cpp viewer.cpp ${backends})
target_include_directories(ctex-viewer PRIVATE ${CTEX_IMGUI_INCLUDE} ${CTEX_IMGUI_INCLUDE}/backends)
target_link_libraries(ctex-viewer PRIVATE ctex_bake_tools ctex_runtime SDL2::SDL2 OpenGL::GL
                                          ${CTEX_IMGUI_LIBRARY} ${CTEX_STB_LIBRARY} ${CMAKE_DL_LIBS})

# The screenshot checker reads the viewer's PNG and its layout file (no window needed).
add_executable(ctex-viewer-check check_screenshot.cpp)
target_link_libraries(ctex-viewer-check PRIVATE ctex_bake_tools)

# Under ctest: bake the built-in set, then run the viewer in a real window under Xvfb with Mesa's
# software OpenGL and check its screenshot. Skipped (exit 77) when no X server can be started.
if(CTEX_BUILD_TESTS AND TARGET ctex-bake)
  enable_testing()
  set(viewer_dir ${CMAKE_CURRENT_BINARY_DIR}/viewer-data)
  add_test(NAME ctex_viewer_synth
           COMMAND ctex-bake synth ${viewer_dir}/frames --frames 160 --quiet)
  add_test(NAME ctex_viewer_bake
           COMMAND ctex-bake bake ${viewer_dir}/frames -o ${viewer_dir}/sprite.ctex --quiet)
  set_tests_properties(ctex_viewer_synth PROPERTIES FIXTURES_SETUP ctex_viewer_frames)
  set_tests_properties(ctex_viewer_bake PROPERTIES FIXTURES_REQUIRED ctex_viewer_frames
                                                   FIXTURES_SETUP ctex_viewer_asset)
  add_test(NAME ctex_viewer_screenshot
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xvfb_test.sh $<TARGET_FILE:ctex-viewer>
                   $<TARGET_FILE:ctex-viewer-check> ${viewer_dir}/sprite.ctex ${viewer_dir})
  set_tests_properties(ctex_viewer_screenshot PROPERTIES FIXTURES_REQUIRED ctex_viewer_asset
                                                         SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
