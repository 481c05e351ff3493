// Every key of a parsed job file as "path -> value text", sorted by path: object[0].size ->
// "[0.1, 0.2, 0.1]". The simulation cache compares these to tell whether a cache was made from
// the same physics (pipeline/sim_cache.h); written values only, defaults are not listed.
#pragma once

#include <map>
#include <string>

#include <toml++/toml.h>

namespace pba {

std::map<std::string, std::string> flatten_keys(const toml::table& root);

}  // namespace pba
