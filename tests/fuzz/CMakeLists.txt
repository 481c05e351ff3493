# libFuzzer harnesses (configure with -DPBA_FUZZ=ON and clang; scripts/fuzz does both).
# The code under test is compiled here again with the fuzzer's coverage and ASan+UBSan, and so
# are toml++ and tinyobjloader (header-only), so their parsers are explored and checked too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PBA_FUZZ needs clang (libFuzzer): CXX=clang++-14 cmake -DPBA_FUZZ=ON ...")
endif()
set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer -g)
file(GLOB job_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/job/*.cpp
                                     ${CMAKE_SOURCE_DIR}/src/util/*.cpp)
set(mesh_srcs ${CMAKE_SOURCE_DIR}/src/geometry/mesh_loader.cpp
              ${CMAKE_SOURCE_DIR}/src/geometry/ply_reader.cpp
              ${CMAKE_SOURCE_DIR}/src/geometry/mesh_check.cpp
              ${CMAKE_CURRENT_SOURCE_DIR}/tinyobj_impl.cpp)
get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(tinyobj_includes tinyobjloader::tinyobjloader INTERFACE_INCLUDE_DIRECTORIES)

add_library(pba_fuzz_code STATIC ${job_srcs} ${mesh_srcs}
                                 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_targets.cpp)
target_include_directories(pba_fuzz_code PUBLIC ${CMAKE_SOURCE_DIR}/src ${toml_includes}
                                                 ${tinyobj_includes})
target_compile_definitions(pba_fuzz_code PUBLIC TOML_HEADER_ONLY=1 TINYOBJLOADER_USE_DOUBLE)
target_compile_options(pba_fuzz_code PUBLIC ${fuzz_flags})
target_link_libraries(pba_fuzz_code PUBLIC Eigen3::Eigen)
# Source properties are per directory: the top level's PBA_VERSION does not reach this one.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/util/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS PBA_VERSION="${PROJECT_VERSION}")

function(pba_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pba_fuzz_code)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()
pba_fuzzer(fuzz_job fuzz_job.cpp)
pba_fuzzer(fuzz_obj fuzz_mesh.cpp PBA_FUZZ_EXTENSION=".obj")
pba_fuzzer(fuzz_ply fuzz_mesh.cpp PBA_FUZZ_EXTENSION=".ply")
