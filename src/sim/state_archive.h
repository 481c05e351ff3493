// The simulator's evolving state as bytes, for checkpoints (pipeline/checkpoint.h). Each class
// that holds state lists its members once, in `template <class A> void state(A& a)`, calling
// a(member, ...); the same list writes them (StateWriter) and reads them back (StateReader), so
// the two cannot disagree. Members: arithmetic values, Eigen fixed-size matrices, trivially
// copyable structs, std::vector and std::optional of those, and classes with their own state()
// (which a struct with padding needs too, or its bytes would not be reproducible).
// Bytes are native (little endian, checked by the checkpoint); the reader checks every length.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "util/byte_reader.h"

namespace pba {

namespace archive_detail {
template <typename T>
struct is_vector : std::false_type {};
template <typename T, typename A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <typename T>
struct is_optional : std::false_type {};
template <typename T>
struct is_optional<std::optional<T>> : std::true_type {};
// Copied as raw bytes: arithmetic types, trivially copyable structs and Eigen's fixed matrices.
template <typename T>
constexpr bool is_flat_type() {
  if constexpr (requires {
                  typename T::Scalar;
                  T::SizeAtCompileTime;
                })  // Eigen
    return T::SizeAtCompileTime != Eigen::Dynamic;
  else
    return std::is_trivially_copyable_v<T> && !std::is_pointer_v<T>;
}
// Raw bytes unless the type lists its members itself (one with padding must).
template <typename T>
constexpr bool is_flat() {
  return is_flat_type<T>() && !requires {
    &T::template state<int>;
  };
}
}  // namespace archive_detail

class StateWriter {
 public:
  static constexpr bool reading = false;
  template <typename... T>
  void operator()(const T&... v) {
    (put(v), ...);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  template <typename T>
  void put(const T& v) {
    using namespace archive_detail;
    if constexpr (requires(T & t, StateWriter & w) { t.state(w); }) {
      const_cast<T&>(v).state(*this);  // state() only reads members when writing
    } else if constexpr (is_flat<T>()) {
      bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    } else if constexpr (is_vector<T>::value) {
      put(static_cast<std::uint64_t>(v.size()));
      if constexpr (is_flat<typename T::value_type>())
        bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof v[0]);
      else
        for (const auto& e : v) put(e);
    } else if constexpr (is_optional<T>::value) {
      put(static_cast<std::uint8_t>(v.has_value()));
      if (v) put(*v);
    }
  }
  std::string bytes_;
};

class StateReader {
 public:
  static constexpr bool reading = true;
  // `what` names the source in errors ("DIR/checkpoint.pbak").
  StateReader(const std::string& bytes, const std::string& what)
      : in_(bytes, what + ": damaged checkpoint (its state is shorter than it says)") {}
  // The reader views `bytes`: a temporary would dangle.
  StateReader(std::string&&, const std::string&) = delete;
  template <typename... T>
  void operator()(T&... v) {
    (get(v), ...);
  }
  bool done() const { return in_.done(); }

 private:
  template <typename T>
  void get(T& v) {
    using namespace archive_detail;
    if constexpr (requires(T & t, StateReader & r) { t.state(r); }) {
      v.state(*this);
    } else if constexpr (is_flat<T>()) {
      in_.take(&v, sizeof v);
    } else if constexpr (is_vector<T>::value) {
      std::uint64_t n = 0;
      get(n);
      using E = typename T::value_type;
      if (n > in_.left()) in_.too_short();  // every element takes at least one byte
      v.resize(n);
      if constexpr (is_flat<E>())
        in_.take(v.data(), n * sizeof(E));
      else
        for (auto& e : v) get(e);
    } else if constexpr (is_optional<T>::value) {
      std::uint8_t has = 0;
      get(has);
      if (!has) {
        v.reset();
      } else {
        if (!v) v.emplace();
        get(*v);
      }
    }
  }
  ByteReader in_;
};

}  // namespace pba
