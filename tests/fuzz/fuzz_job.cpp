// libFuzzer harness: the job-file parser and validator (src/job/). Build: scripts/fuzz.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pba::fuzz::run_job_parser(data, size);
  return 0;
}
