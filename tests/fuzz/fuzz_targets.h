// The code under fuzzing, shared by the libFuzzer harnesses (tests/fuzz/fuzz_*.cpp, built with
// -DPBA_FUZZ=ON) and the regular corpus test (corpus_test.cpp): bad input must end in a clean
// InputError; any other exception, a crash or a sanitizer report is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pba::fuzz {

enum class Outcome { kAccepted, kInputError };

// Parses and validates the bytes as a job file (named `<dir>/fuzz.toml` in messages).
Outcome run_job_parser(const std::uint8_t* data, std::size_t size);

// Writes the bytes to a scratch file with `extension` (".obj" or ".ply") and loads it as a
// mesh, then runs the solid checks and the orientation on what loaded.
Outcome run_mesh_loader(const std::uint8_t* data, std::size_t size, const std::string& extension);

}  // namespace pba::fuzz
