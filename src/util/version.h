// pba's version (CMake's project version), for --version, --stats, export headers and the
// simulation cache's manifest.
#pragma once

namespace pba {

const char* pba_version();

}  // namespace pba
