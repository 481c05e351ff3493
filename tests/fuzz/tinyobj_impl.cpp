// tinyobjloader compiled from its header into the fuzzers, so it is instrumented too (the normal
// build links Debian's shared library instead).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
