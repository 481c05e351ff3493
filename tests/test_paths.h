// Where the source tree and the pba binary are. The paths are defined in a file that CMake
// generates (build/tests/test_paths.cpp), not passed as compile flags: an absolute path in the
// flags of every test would make ccache miss the whole test binary in each new checkout.
#pragma once

namespace pba::test_paths {
const char* source_dir();
const char* pba_binary();
}  // namespace pba::test_paths

#define PBA_SOURCE_DIR ::pba::test_paths::source_dir()
#define PBA_BINARY ::pba::test_paths::pba_binary()
