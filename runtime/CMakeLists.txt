# SPDX-License-Identifier: MIT
# The runtime, what a game links: FlatBuffers (headers only) and GLM; no exceptions. Two builds of
# the same sources:
#   ctex_runtime         static libctex.a, default visibility: the baker, tests and samples link it
#   ctex_runtime_shared  libctex.so.MAJOR, hidden visibility: only CTEX_API declarations (the C API
#                        and the public C++ classes, include/ctex/export.h) are exported; it links
#                        libstdc++ and libm itself, so a C program needs only -lctex
file(GLOB CTEX_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# mmap where the platform has it; a plain read into memory otherwise, or when asked
# (CTEX_NO_MMAP, e.g. for a platform whose <sys/mman.h> exists but does not work).
include(CheckIncludeFileCXX)
check_include_file_cxx(sys/mman.h CTEX_HAVE_SYS_MMAN_H)
option(CTEX_NO_MMAP "Read asset files into memory instead of memory-mapping them" OFF)
if(CTEX_NO_MMAP OR NOT CTEX_HAVE_SYS_MMAN_H)
  set(CTEX_RUNTIME_NO_MMAP ON)
else()
  set(CTEX_RUNTIME_NO_MMAP OFF)
endif()

function(ctex_runtime_setup target)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The generated schema header is needed to build the runtime only, never by its users.
  target_link_libraries(${target} PUBLIC glm::glm PRIVATE $<BUILD_INTERFACE:ctex_schema>)
  target_compile_options(${target} PRIVATE -fno-exceptions)
  # VersionString() is the project's version, so the package and the library never disagree.
  target_compile_definitions(${target} PRIVATE CTEX_VERSION_STRING="${PROJECT_VERSION}")
  if(CTEX_RUNTIME_NO_MMAP)
    target_compile_definitions(${target} PRIVATE CTEX_NO_MMAP=1)
  endif()
  # libctex.a and libctex.so side by side, as a distribution ships them.
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ctex)
endfunction()

add_library(ctex_runtime STATIC ${CTEX_RUNTIME_SOURCES})
add_library(ctex::runtime ALIAS ctex_runtime)
ctex_runtime_setup(ctex_runtime)
set_target_properties(ctex_runtime PROPERTIES EXPORT_NAME runtime)

add_library(ctex_runtime_shared SHARED ${CTEX_RUNTIME_SOURCES})
add_library(ctex::runtime_shared ALIAS ctex_runtime_shared)
ctex_runtime_setup(ctex_runtime_shared)
set_target_properties(ctex_runtime_shared PROPERTIES
  EXPORT_NAME runtime_shared
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(ctex_runtime_shared PRIVATE CTEX_BUILDING_SHARED INTERFACE CTEX_USING_SHARED)
# Every symbol resolved at link time, so the library carries its own NEEDED entries (libstdc++,
# libm). Not with sanitizers: Clang leaves their runtime to the executable.
if(NOT CTEX_SANITIZE)
  target_link_options(ctex_runtime_shared PRIVATE -Wl,--no-undefined)
endif()

# The same sources in WebAssembly, with the npm package around them (web/CMakeLists.txt).
add_subdirectory(web)
