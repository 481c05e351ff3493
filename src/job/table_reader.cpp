#include "job/table_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "job/suggest.h"
#include "util/text.h"

namespace pba {

namespace {

[[noreturn]] void fail_at(const toml::node& node, const std::string& file, const std::string& path,
                          const std::string& what) {
  throw InputError(loc_of(node, file), path + ": " + what);
}

// User text is shortened and its control characters escaped (util/text.h).
std::string quoted(std::string_view s) {
  return "\"" + shorten(s) + "\"";
}

// Reads a finite number (integer or float) from a node.
double node_number(const toml::node& node, const std::string& file, const std::string& path,
                   const Range& range) {
  const std::string expected = "a number" + range.str();
  double v = 0.0;
  if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v = f->get();
    if (!std::isfinite(v))
      fail_at(node, file, path, "expected a finite number, got " + describe(node));
  } else {
    fail_at(node, file, path, "expected " + expected + ", got " + describe(node));
  }
  if (!range.contains(v))
    fail_at(node, file, path, "expected " + expected + ", got " + describe(node));
  return v;
}

Vec3d node_vec3(const toml::node& node, const std::string& file, const std::string& path,
                const Range& component) {
  const auto* array = node.as_array();
  if (!array || array->size() != 3)
    fail_at(node, file, path,
            "expected an array of 3 numbers" + component.str() + ", got " + describe(node));
  Vec3d v{};
  for (std::size_t i = 0; i < 3; ++i)
    v[i] = node_number(*array->get(i), file, path + "[" + std::to_string(i) + "]", component);
  return v;
}

}  // namespace

// === Ranges

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::str() const {
  if (lo && hi)
    return std::string(" in ") + (lo_open ? "(" : "[") + format_number(*lo) + ", " +
           format_number(*hi) + (hi_open ? ")" : "]");
  if (lo) return (lo_open ? " > " : " >= ") + format_number(*lo);
  if (hi) return (hi_open ? " < " : " <= ") + format_number(*hi);
  return "";
}

Range greater(double lo) {
  return Range{lo, std::nullopt, true, false};
}
Range at_least(double lo) {
  return Range{lo, std::nullopt, false, false};
}
Range closed(double lo, double hi) {
  return Range{lo, hi, false, false};
}
Range half_open(double lo, double hi) {
  return Range{lo, hi, false, true};
}
Range open_closed(double lo, double hi) {
  return Range{lo, hi, true, false};
}
Range open_interval(double lo, double hi) {
  return Range{lo, hi, true, true};
}

// === Formatting

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

std::string format_vec(const Vec3d& v) {
  return "[" + format_number(v[0]) + ", " + format_number(v[1]) + ", " + format_number(v[2]) + "]";
}

std::string describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::integer:
      return std::to_string(node.as_integer()->get());
    case toml::node_type::floating_point: {
      // Keep "1280.0" recognisable as a float where an integer was expected.
      std::string s = format_number(node.as_floating_point()->get());
      if (s.find_first_of(".ena") == std::string::npos) s += ".0";
      return s;
    }
    case toml::node_type::boolean:
      return node.as_boolean()->get() ? "true" : "false";
    case toml::node_type::string:
      return "string " + quoted(node.as_string()->get());
    case toml::node_type::array: {
      const std::size_t n = node.as_array()->size();
      return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
    }
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

FileLoc loc_of(const toml::source_region& region, const std::string& file) {
  // A command-line override (job/overrides.h) names its option, not a place in the file.
  if (region.path && !region.path->empty() && *region.path != file) return FileLoc{*region.path};
  // The root table has no position; point at the start of the file.
  const int line = region.begin.line > 0 ? static_cast<int>(region.begin.line) : 1;
  const int column = region.begin.line > 0 ? static_cast<int>(region.begin.column) : 1;
  return FileLoc{file, line, column};
}

FileLoc loc_of(const toml::node& node, const std::string& file) {
  return loc_of(node.source(), file);
}

// === TableReader

TableReader::TableReader(const toml::table& table, std::string key_path, const std::string& file)
    : table_(table), path_(std::move(key_path)), file_(file) {}

std::string TableReader::path_of(std::string_view key) const {
  return path_.empty() ? shorten(key) : path_ + "." + shorten(key);
}

FileLoc TableReader::table_loc() const {
  return loc_of(table_, file_);
}

FileLoc TableReader::loc_of_key(std::string_view key) const {
  const toml::node* node = table_.get(key);
  return node ? loc_of(*node, file_) : table_loc();
}

const toml::node* TableReader::peek(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  return table_.get(key);
}

const toml::node& TableReader::need(std::string_view key, const std::string& expected) {
  const toml::node* node = peek(key);
  if (!node)
    throw InputError(table_loc(), path_of(key) + ": missing required key, expected " + expected);
  return *node;
}

void TableReader::fail(std::string_view key, const std::string& what) const {
  throw InputError(loc_of_key(key), path_of(key) + ": " + what);
}

double TableReader::number(std::string_view key, double fallback, const Range& range) {
  const toml::node* node = peek(key);
  return node ? node_number(*node, file_, path_of(key), range) : fallback;
}

double TableReader::required_number(std::string_view key, const Range& range) {
  return node_number(need(key, "a number" + range.str()), file_, path_of(key), range);
}

std::optional<double> TableReader::optional_number(std::string_view key, const Range& range) {
  const toml::node* node = peek(key);
  if (!node) return std::nullopt;
  return node_number(*node, file_, path_of(key), range);
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, const Range& range) {
  const toml::node* node = peek(key);
  if (!node) return fallback;
  const auto* i = node->as_integer();
  if (!i || !range.contains(static_cast<double>(i->get())))
    fail_at(*node, file_, path_of(key),
            "expected an integer" + range.str() + ", got " + describe(*node));
  return i->get();
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  const toml::node* node = peek(key);
  if (!node) return fallback;
  const auto* b = node->as_boolean();
  if (!b) fail_at(*node, file_, path_of(key), "expected true or false, got " + describe(*node));
  return b->get();
}

std::string TableReader::string(std::string_view key, const std::string& fallback) {
  const toml::node* node = peek(key);
  if (!node) return fallback;
  const auto* s = node->as_string();
  if (!s || s->get().empty())
    fail_at(*node, file_, path_of(key), "expected a non-empty string, got " + describe(*node));
  return s->get();
}

std::string TableReader::required_string(std::string_view key) {
  need(key, "a non-empty string");
  return string(key, "");
}

Vec3d TableReader::vec3(std::string_view key, const Vec3d& fallback, const Range& component) {
  const toml::node* node = peek(key);
  return node ? node_vec3(*node, file_, path_of(key), component) : fallback;
}

Vec3d TableReader::required_vec3(std::string_view key, const Range& component) {
  return node_vec3(need(key, "an array of 3 numbers" + component.str()), file_, path_of(key),
                   component);
}

Vec3d TableReader::direction(std::string_view key, const Vec3d& fallback) {
  const Vec3d v = vec3(key, fallback);
  const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(length > 0.0) || !std::isfinite(length))
    fail(key, "expected a non-zero vector, got " + format_vec(v));
  return {v[0] / length, v[1] / length, v[2] / length};
}

std::vector<double> TableReader::numbers(std::string_view key, std::size_t count, const Range& each,
                                         std::string_view entries) {
  const std::string expected = "an array of " + std::to_string(count) + " number" +
                               (count == 1 ? "" : "s") + " " + std::string(entries);
  const toml::node& node = need(key, expected);
  const auto* array = node.as_array();
  if (!array || array->size() != count)
    fail_at(node, file_, path_of(key), "expected " + expected + ", got " + describe(node));
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i)
    values.push_back(
        node_number(*array->get(i), file_, path_of(key) + "[" + std::to_string(i) + "]", each));
  return values;
}

std::size_t TableReader::one_of(std::string_view key, std::size_t fallback_index,
                                const std::vector<std::string_view>& names) {
  const toml::node* node = peek(key);
  if (!node) return fallback_index;
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + quoted(n);
  const auto* s = node->as_string();
  if (s) {
    const auto it = std::find(names.begin(), names.end(), s->get());
    if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  }
  std::string what = "expected one of " + allowed + ", got " + describe(*node);
  if (s) {
    const std::vector<std::string> candidates(names.begin(), names.end());
    if (const auto guess = closest_match(s->get(), candidates))
      what += "; did you mean " + quoted(*guess) + "?";
  }
  fail_at(*node, file_, path_of(key), what);
}

const toml::table* TableReader::table(std::string_view key) {
  const toml::node* node = peek(key);
  if (!node) return nullptr;
  const auto* t = node->as_table();
  if (!t) fail_at(*node, file_, path_of(key), "expected a table, got " + describe(*node));
  return t;
}

std::vector<const toml::table*> TableReader::tables(std::string_view key) {
  const toml::node* node = peek(key);
  if (!node) return {};
  const auto* array = node->as_array();
  if (!array || !array->is_array_of_tables())
    fail_at(*node, file_, path_of(key),
            "expected an array of tables (write [[" + path_of(key) + "]]), got " + describe(*node));
  std::vector<const toml::table*> result;
  for (const auto& element : *array) result.push_back(element.as_table());
  return result;
}

void TableReader::finish(std::string_view context) const {
  // toml++ keeps keys sorted by name; report the unknown key that comes first in the file.
  const toml::key* first = nullptr;
  const toml::node* first_node = nullptr;
  for (const auto& [key, node] : table_) {
    if (std::find(known_.begin(), known_.end(), key.str()) != known_.end()) continue;
    const auto& b = key.source().begin;
    if (!first || b.line < first->source().begin.line ||
        (b.line == first->source().begin.line && b.column < first->source().begin.column)) {
      first = &key;
      first_node = &node;
    }
  }
  if (!first) return;
  const bool is_table = first_node->is_table() || first_node->is_array_of_tables();
  std::string what = is_table ? "unknown table" : "unknown key";
  if (!context.empty()) what += " " + std::string(context);
  if (const auto guess = closest_match(first->str(), known_)) {
    what += "; did you mean '" + *guess + "'?";
  } else {
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    what += " (known keys here: " + list + ")";
  }
  throw InputError(loc_of(first->source(), file_), path_of(first->str()) + ": " + what);
}

}  // namespace pba
