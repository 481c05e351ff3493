// Which elastic energy a material uses (docs/physics.md "Material models"); its own header so the
// job layer can name it without the simulator's types.
#pragma once

#include <cstdint>

namespace pba {

// St. Venant-Kirchhoff, the paper's Hooke stress of the Green strain, or stable neo-Hookean, which
// keeps pushing an inverted or flattened phyxel back where StVK's energy lets it stay folded.
enum class ElasticModel : std::uint8_t { StVK, NeoHookean };

}  // namespace pba
