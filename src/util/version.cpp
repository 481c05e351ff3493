#include "util/version.h"

#ifndef PBA_VERSION
#error "PBA_VERSION is defined for this file only, by CMakeLists.txt"
#endif

namespace pba {

const char* pba_version() {
  return PBA_VERSION;
}

}  // namespace pba
