// Test hook for the numerical watchdog: PBA_TEST_INJECT_NAN=FRAME:PHYXEL[:position|velocity]
// makes the run write a NaN into that phyxel's position or velocity (default velocity) just
// before it simulates FRAME, so the per-substep check must stop it with the frame, phyxel and
// quantity named (tests/app/numerical_fault_test.cpp). Unset in normal use: nothing happens.
// Test tooling, outside the product libraries: the `pba` driver passes the hook to the
// pipeline as its per-frame callback (RenderOptions::before_frame).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>

#include "sim/simulator.h"

namespace pba {

struct NanInjection {
  int frame = 0;
  std::size_t phyxel = 0;
  bool position = false;  // else the velocity
};

// Parses PBA_TEST_INJECT_NAN; InputError when it is set but malformed.
std::optional<NanInjection> nan_injection_from_env();

// Writes the NaN when `frame` is the injection's frame (InputError if the phyxel does not exist).
void inject_nan(const std::optional<NanInjection>& injection, int frame, Simulator& sim);

// The injection of PBA_TEST_INJECT_NAN as a per-frame callback; empty when it is unset.
std::function<void(int frame, Simulator& sim)> nan_injection_hook();

}  // namespace pba
