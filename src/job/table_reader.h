// Table-driven reading of one TOML table: each call reads a key with a type and a range,
// records the key as known, and finish() reports every key nobody asked for. Every error
// is an InputError "FILE:LINE:COLUMN: KEY.PATH: expected ..., got ...".
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "util/error.h"
#include "util/vec.h"

namespace pba {

// An interval of allowed numbers; unbounded sides are nullopt.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const;
  // " > 0", " in [0, 0.5)", or "" when unbounded: appended to "a number".
  std::string str() const;
};

Range greater(double lo);                   // (lo, inf)
Range at_least(double lo);                  // [lo, inf)
Range closed(double lo, double hi);         // [lo, hi]
Range half_open(double lo, double hi);      // [lo, hi)
Range open_closed(double lo, double hi);    // (lo, hi]
Range open_interval(double lo, double hi);  // (lo, hi)

// Shortest round-trip text of a number ("0.6", "1e+07", "nan").
std::string format_number(double v);
std::string format_vec(const Vec3d& v);
// What a node holds, for the "got ..." part of a message.
std::string describe(const toml::node& node);
FileLoc loc_of(const toml::node& node, const std::string& file);
FileLoc loc_of(const toml::source_region& region, const std::string& file);

class TableReader {
 public:
  // key_path: the table's own path ("" for the root, "object[0].material").
  TableReader(const toml::table& table, std::string key_path, const std::string& file);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  std::string path_of(std::string_view key) const;
  FileLoc table_loc() const;
  // The key's value when present, else this table (where a missing key belongs).
  FileLoc loc_of_key(std::string_view key) const;

  // Marks the key known; returns its node or nullptr.
  const toml::node* peek(std::string_view key);
  bool has(std::string_view key) { return peek(key) != nullptr; }

  // Integers are accepted for numbers; nan and inf never are.
  double number(std::string_view key, double fallback, const Range& range = {});
  double required_number(std::string_view key, const Range& range = {});
  std::optional<double> optional_number(std::string_view key, const Range& range = {});
  std::int64_t integer(std::string_view key, std::int64_t fallback, const Range& range = {});
  bool boolean(std::string_view key, bool fallback);
  // Non-empty strings.
  std::string string(std::string_view key, const std::string& fallback);
  std::string required_string(std::string_view key);
  // Arrays of exactly 3 numbers, each in `component`.
  Vec3d vec3(std::string_view key, const Vec3d& fallback, const Range& component = {});
  Vec3d required_vec3(std::string_view key, const Range& component = {});
  // A non-zero vector, returned normalised.
  Vec3d direction(std::string_view key, const Vec3d& fallback);
  // An array of exactly `count` numbers; names the entries in messages (e.g. "[radius, height]").
  std::vector<double> numbers(std::string_view key, std::size_t count, const Range& each,
                              std::string_view entries);
  // One of `names`; returns its index (fallback_index when absent).
  std::size_t one_of(std::string_view key, std::size_t fallback_index,
                     const std::vector<std::string_view>& names);

  template <typename T>
  T choice(std::string_view key, T fallback,
           std::initializer_list<std::pair<std::string_view, T>> options);

  // A sub-table, or nullptr when absent.
  const toml::table* table(std::string_view key);
  // An array of tables ([[key]]); empty when absent.
  std::vector<const toml::table*> tables(std::string_view key);

  // Throws at the key's value (or this table when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

  // Reports the first (in file order) key that no call asked for. `context` is added to the
  // message, e.g. "for a plane collider".
  void finish(std::string_view context = {}) const;

 private:
  const toml::node& need(std::string_view key, const std::string& expected);

  const toml::table& table_;
  std::string path_;
  std::string file_;
  std::vector<std::string> known_;
};

template <typename T>
T TableReader::choice(std::string_view key, T fallback,
                      std::initializer_list<std::pair<std::string_view, T>> options) {
  std::vector<std::string_view> names;
  std::size_t fallback_index = 0;
  for (const auto& [name, value] : options) {
    if (value == fallback) fallback_index = names.size();
    names.push_back(name);
  }
  return std::data(options)[one_of(key, fallback_index, names)].second;
}

}  // namespace pba
