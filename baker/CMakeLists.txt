# SPDX-License-Identifier: MIT
# The offline half, in three rooms:
#   core/   ctex_bake        the pipeline: frames -> distances -> graph -> embedding -> path tables
#                            -> asset, and Bake(), the whole bake as one call
#   tools/  ctex_bake_tools  what is not the pipeline: glTF loading and toon rendering, the
#                            built-in synthetic set, plots, the HTML report, GIFs; depends on core
#   cli/    ctex-bake        parses arguments, calls the libraries, prints
# Sources are globbed so each stage is one .cpp beside its header.

# Every target that sees Eigen types must agree on their alignment, or a matrix allocated in one
# translation unit and freed in another mismatches (the baker may be built for AVX-512, a user of
# its headers not). 64 bytes is what AVX-512 asks for and is harmless elsewhere.
set(CTEX_EIGEN_ABI EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=64)

# -march=native (and its warning fixes) for one target of ours; never PUBLIC.
function(ctex_baker_native target)
  if(CTEX_NATIVE_ARCH)
    target_compile_options(${target} PRIVATE -march=native)
    # GCC 12 reports a false -W(maybe-)uninitialized inside Eigen's AVX-512 GEMM packing
    # (avx512fintrin.h's deliberately undefined `__Y = __Y` operand) wherever a float product is
    # inlined, -Wuninitialized in the sanitizer build; neither is ours.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
    endif()
  endif()
endfunction()

file(GLOB CTEX_BAKE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(ctex_bake STATIC ${CTEX_BAKE_SOURCES})
add_library(ctex::bake ALIAS ctex_bake)
# Installed, the headers come with ctex::runtime's include directory (cmake/ctexInstall.cmake).
target_include_directories(ctex_bake PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_compile_definitions(ctex_bake PUBLIC ${CTEX_EIGEN_ABI})
target_link_libraries(ctex_bake
  PUBLIC ctex_runtime Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE OpenImageIO::OpenImageIO Spectra::Spectra ctex_schema)
ctex_baker_native(ctex_bake)

file(GLOB CTEX_BAKE_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
add_library(ctex_bake_tools STATIC ${CTEX_BAKE_TOOLS_SOURCES})
add_library(ctex::bake_tools ALIAS ctex_bake_tools)
target_link_libraries(ctex_bake_tools PUBLIC ctex_bake PRIVATE OpenImageIO::OpenImageIO TinyGLTF::TinyGLTF)
ctex_baker_native(ctex_bake_tools)

file(GLOB CTEX_BAKE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(ctex-bake ${CTEX_BAKE_CLI_SOURCES})
target_link_libraries(ctex-bake PRIVATE ctex_bake_tools)
# Executables that link the baker are built like it, so the linker never picks a slower copy of an
# inline Eigen kernel that both instantiate.
ctex_baker_native(ctex-bake)
