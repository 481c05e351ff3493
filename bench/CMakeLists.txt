find_package(benchmark REQUIRED)
# Each bench/*_bench.cpp is its own executable: bench_<name>.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pba_pipeline benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PBA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             PBA_BENCH_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endforeach()
