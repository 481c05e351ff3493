// libFuzzer harness: the mesh loader and the solid checks (src/geometry/), built twice, as
// fuzz_obj and fuzz_ply (PBA_FUZZ_EXTENSION picks the file extension). Build: scripts/fuzz.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pba::fuzz::run_mesh_loader(data, size, PBA_FUZZ_EXTENSION);
  return 0;
}
