cmake_minimum_required(VERSION 3.25)
project(pba VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Results must not depend on the build machine: no -march=native, no -ffast-math.
option(PBA_NATIVE "Tune for the build machine (results may differ across machines)" OFF)
option(PBA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PBA_BUILD_BENCH "Build the benchmarks" ON)
option(PBA_FUZZ "Build only the libFuzzer harnesses of tests/fuzz (clang; scripts/fuzz)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(Threads REQUIRED)
find_package(Freetype REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-ft cairo-pdf cairo-svg)

add_library(pba_flags INTERFACE)
target_compile_options(pba_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                                           -ffp-contract=off
                                           -Wno-restrict) # GCC 12 false positives in <string>
if(PBA_NATIVE)
  target_compile_options(pba_flags INTERFACE -march=native)
endif()
target_include_directories(pba_flags INTERFACE ${CMAKE_SOURCE_DIR}/src)

# pba_module(NAME DEPS ...): one static library per folder of src/.
# A folder may add module-specific rules in src/NAME/module.cmake (target pba_NAME exists then).
function(pba_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(pba_${name} STATIC ${srcs})
    target_link_libraries(pba_${name} PUBLIC pba_flags ${M_DEPS})
  else()
    add_library(pba_${name} INTERFACE)
    target_link_libraries(pba_${name} INTERFACE pba_flags ${M_DEPS})
  endif()
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${name}/module.cmake)
    include(${CMAKE_SOURCE_DIR}/src/${name}/module.cmake)
  endif()
endfunction()

# Leaves first; docs/design.md says who may include whom.
pba_module(util DEPS Eigen3::Eigen)
# Only version.cpp sees the version, so a new version rebuilds one file.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/util/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS PBA_VERSION="${PROJECT_VERSION}")
pba_module(job DEPS pba_util tomlplusplus::tomlplusplus)
pba_module(geometry DEPS pba_util Eigen3::Eigen tinyobjloader::tinyobjloader)
pba_module(render DEPS pba_util glm::glm PkgConfig::OSMESA)
pba_module(video DEPS pba_util PNG::PNG PkgConfig::FFMPEG)
pba_module(sim DEPS pba_util Eigen3::Eigen OpenMP::OpenMP_CXX)
pba_module(surface DEPS pba_sim)
pba_module(pipeline DEPS pba_job pba_geometry pba_sim pba_surface pba_render pba_video
           Threads::Threads Freetype::Freetype PkgConfig::CAIRO)

# Test and tool code kept out of the product libraries: the stress suite's cases and report,
# the fault-injection hook. The `pba` driver links it for `pba stress` and the test hook.
file(GLOB tool_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*.cpp)
add_library(pba_tools STATIC ${tool_srcs})
target_link_libraries(pba_tools PUBLIC pba_pipeline)
target_include_directories(pba_tools PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(pba_tools PRIVATE PBA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The command line: main.cpp (pba-core, every command) and sim_main.cpp (pba-sim) on pba_app
# (main's frame, the thread plan and other helpers the tests use too).
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
list(REMOVE_ITEM app_srcs ${CMAKE_SOURCE_DIR}/src/app/main.cpp
     ${CMAKE_SOURCE_DIR}/src/app/sim_main.cpp)
add_library(pba_app STATIC ${app_srcs})
target_link_libraries(pba_app PUBLIC pba_pipeline pba_tools CLI11::CLI11)
add_executable(pba_core src/app/main.cpp)
set_target_properties(pba_core PROPERTIES OUTPUT_NAME pba-core)
target_link_libraries(pba_core PRIVATE pba_app)
# pba-sim: simulate and validate only, which the launcher runs instead of pba-core. Linked with
# --as-needed, it records none of the renderer's, video's and figure's libraries that pba_pipeline
# names, since none of its objects calls them (tests/app/executables_test.cpp checks).
add_executable(pba_sim_exe src/app/sim_main.cpp)
set_target_properties(pba_sim_exe PROPERTIES OUTPUT_NAME pba-sim)
target_link_libraries(pba_sim_exe PRIVATE pba_app)
target_link_options(pba_sim_exe PRIVATE LINKER:--as-needed)
# `pba` is a launcher that blocks SIGINT / SIGTERM until the program's main has its handlers
# (src/launcher/launcher.c); it runs the pba-sim or pba-core next to it.
add_executable(pba src/launcher/launcher.c)
target_compile_definitions(pba PRIVATE _GNU_SOURCE)
add_dependencies(pba pba_core pba_sim_exe)

if(PBA_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
if(PBA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PBA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
