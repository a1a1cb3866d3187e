# SPDX-License-Identifier: MIT
# Packaging checks: the public headers compile as their users compile them, libctex.so exports
# the API and nothing else, MappedFile works without mmap, and the install is usable from outside
# the build tree (package_test.sh).

# Compile-only: ctex.h as C99 and as C++ with -pedantic, and each public runtime header on its own
# (self-contained, nothing POSIX-only), as C++20 -pedantic. A failure here fails the build.
add_library(ctex_header_c99 OBJECT header_c99.c)
set_target_properties(ctex_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                 C_EXTENSIONS OFF)
target_include_directories(ctex_header_c99 PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(ctex_header_c99 PRIVATE -pedantic -Werror)

file(GLOB ctex_public_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/ctex/*.h)
set(ctex_header_sources)
foreach(header ${ctex_public_headers})
  get_filename_component(name ${header} NAME_WE)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${name}_alone.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"ctex/${name}.h\"\n")
  list(APPEND ctex_header_sources ${source})
endforeach()
add_library(ctex_header_cxx OBJECT ${ctex_header_sources})
target_link_libraries(ctex_header_cxx PRIVATE glm::glm)
target_include_directories(ctex_header_cxx PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(ctex_header_cxx PRIVATE -pedantic -Werror)

# The exported symbols of libctex.so are ctex_* (every C function ctex.h declares) and ctex::.
add_test(NAME ctex_shared_exports
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh
                 $<TARGET_FILE:ctex_runtime_shared> ${PROJECT_SOURCE_DIR}/include/ctex/ctex.h
                 ${CMAKE_C_COMPILER})

if(NOT CTEX_BUILD_BAKER)
  return()
endif()

# MappedFile's plain-read fallback: this executable compiles runtime/mapped_file.cpp itself with
# CTEX_NO_MMAP; its definitions come before the library's, so the linker never takes the library's
# mmap copy (same symbols, one object).
add_executable(mapped_file_fallback_test mapped_file_fallback_test.cpp
                                         ${PROJECT_SOURCE_DIR}/runtime/mapped_file.cpp)
target_compile_definitions(mapped_file_fallback_test PRIVATE CTEX_NO_MMAP=1
                           CTEX_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(mapped_file_fallback_test PRIVATE ctex_runtime ctex_bake ctex_schema
                                                        GTest::gtest GTest::gtest_main)
gtest_discover_tests(mapped_file_fallback_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Install into a temporary prefix and build the consumers against it. Not under the sanitizers:
# the installed libraries are instrumented, and consumers built like a user's (no -fsanitize)
# cannot load them; the release build runs it.
if(CTEX_SANITIZE)
  ctex_add_skipped_test(ctex_package_install
                        "the sanitizer build's libraries are instrumented; the release build runs it")
else()
  add_test(NAME ctex_package_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install-test ${PROJECT_VERSION} ${CMAKE_COMMAND}
                   ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
  set_tests_properties(ctex_package_install PROPERTIES TIMEOUT 300
                       ENVIRONMENT "CMAKE_GENERATOR=${CMAKE_GENERATOR}")
endif()
