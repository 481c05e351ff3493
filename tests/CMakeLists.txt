find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary: every tests/**/*_test.cpp, mirroring src/ (test_main.cpp sets the threads).
file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The two paths the tests need live in one generated file (see test_paths.h).
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp CONTENT
  "#include \"tests/test_paths.h\"
const char* pba::test_paths::source_dir() { return \"${CMAKE_SOURCE_DIR}\"; }
const char* pba::test_paths::pba_binary() { return \"$<TARGET_FILE:pba>\"; }
")
add_executable(pba_tests ${test_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp
                         ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_targets.cpp
                         ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp)
target_link_libraries(pba_tests PRIVATE pba_app pba_tools GTest::gtest)
add_dependencies(pba_tests pba)
gtest_discover_tests(pba_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# A real one-node Slurm cluster on localhost (tests/slurm/run_local_cluster.sh): a sweep and a
# clip in pieces through sbatch, checked against local runs. Exit 77 = skipped (no Slurm).
add_test(NAME SlurmLocalCluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run_local_cluster.sh $<TARGET_FILE:pba>)
set_tests_properties(SlurmLocalCluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 540)

# No function in src/ over 100 lines (scripts/check-function-length, with its allow-list), and
# a check that the script fails on a 101-line function.
add_test(NAME FunctionLength COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-function-length)
add_test(NAME FunctionLengthCheckFails
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repository/check_function_length_test.sh)
