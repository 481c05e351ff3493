#include "tools/fault_injection.h"

#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include "util/error.h"

namespace pba {

std::optional<NanInjection> nan_injection_from_env() {
  const char* env = std::getenv("PBA_TEST_INJECT_NAN");
  if (!env || !*env) return std::nullopt;
  std::istringstream in(env);
  NanInjection n;
  char colon = 0;
  std::string quantity = "velocity";
  long long frame = -1, phyxel = -1;
  if (!(in >> frame >> colon) || colon != ':' || !(in >> phyxel) || frame < 0 || phyxel < 0)
    throw InputError(
        std::string("PBA_TEST_INJECT_NAN: expected FRAME:PHYXEL[:position|velocity], got '") + env +
        "'");
  if (in >> colon) {
    if (colon != ':' || !(in >> quantity) || (quantity != "position" && quantity != "velocity"))
      throw InputError(
          std::string("PBA_TEST_INJECT_NAN: expected FRAME:PHYXEL[:position|velocity], got '") +
          env + "'");
  }
  n.frame = static_cast<int>(frame);
  n.phyxel = static_cast<std::size_t>(phyxel);
  n.position = quantity == "position";
  return n;
}

void inject_nan(const std::optional<NanInjection>& injection, int frame, Simulator& sim) {
  if (!injection || injection->frame != frame) return;
  Phyxels& p = sim.mutable_phyxels();
  if (injection->phyxel >= p.size())
    throw InputError("PBA_TEST_INJECT_NAN: phyxel " + std::to_string(injection->phyxel) +
                     " does not exist (the job has " + std::to_string(p.size()) + ")");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  (injection->position ? p.position : p.velocity)[injection->phyxel].x() = nan;
}

std::function<void(int, Simulator&)> nan_injection_hook() {
  const std::optional<NanInjection> injection = nan_injection_from_env();
  if (!injection) return {};
  return [injection](int frame, Simulator& sim) { inject_nan(injection, frame, sim); };
}

}  // namespace pba
