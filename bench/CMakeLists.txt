# SPDX-License-Identifier: MIT
# One Google Benchmark program per bench_*.cpp. Run them by hand; figures go in docs/benchmarks.md.
# bench_quality.cpp is a plain program (transition quality over a set, run by bench/quality.sh).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ctex_bake_tools benchmark::benchmark)
  ctex_baker_native(${name})
  target_compile_definitions(${name} PRIVATE CTEX_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
endforeach()

# Not a timing benchmark: compares frame orders for the compressed first-move rows.
add_executable(first_move_orders first_move_orders.cpp)
target_link_libraries(first_move_orders PRIVATE ctex_bake)
ctex_baker_native(first_move_orders)

# Not a timing benchmark: made inbetweens between the poses of pose sheets (docs/INBETWEENS.md).
add_executable(inbetween_sheets inbetween_sheets.cpp)
target_link_libraries(inbetween_sheets PRIVATE ctex_bake)
ctex_baker_native(inbetween_sheets)
target_compile_definitions(inbetween_sheets PRIVATE
  CTEX_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
