// The stress suite's report: a Markdown table (docs/stability_table.md) and the same as CSV.
#pragma once

#include <string>
#include <vector>

#include "tools/stress_case.h"

namespace pba {

std::string stress_markdown(const std::vector<StressResult>& results,
                            const std::vector<StepSearch>& searches);
std::string stress_csv(const std::vector<StressResult>& results,
                       const std::vector<StepSearch>& searches);

}  // namespace pba
