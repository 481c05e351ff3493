// Memory accounting for the benchmark: bytes reserved by a set of vectors.
#pragma once

#include <cstddef>
#include <vector>

namespace pba {

template <typename... T>
std::size_t capacity_bytes(const std::vector<T>&... v) {
  return ((v.capacity() * sizeof(T)) + ... + std::size_t{0});
}

}  // namespace pba
