#pragma once
/// Reading one table of a case file: typed values with ranges and defaults, unknown keys reported with a
/// suggestion, and the "--set key=value" overrides. Internal to io/ (the only module that sees toml++).
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/core/error.hpp"
#include "mps/core/types.hpp"

namespace mps::io {

using Problems = std::vector<InputProblem>;

/// Allowed interval of a number, with the words used when a value falls outside it.
struct Range {
  double low = -INFINITY, high = INFINITY;
  bool low_open = false, high_open = false;

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above = low_open ? v > low : v >= low;
    const bool below = high_open ? v < high : v <= high;
    return above && below;
  }
  std::string describe() const {
    auto num = [](double v) { return fmt::format("{:g}", v); };
    if (std::isinf(high))
      return low_open ? "must be greater than " + num(low) : "must be at least " + num(low);
    if (std::isinf(low)) return high_open ? "must be less than " + num(high) : "must be at most " + num(high);
    return fmt::format("must be {} {} and {} {}", low_open ? "above" : "at least", num(low),
                       high_open ? "below" : "at most", num(high));
  }
};
inline const Range any_number{};
inline const Range positive{0, INFINITY, true, false};
inline const Range non_negative{0, INFINITY, false, false};
inline Range at_least(double v) {
  return {v, INFINITY, false, false};
}
inline Range between(double a, double b) {
  return {a, b, false, false};
}

inline std::string type_name(const toml::node& n) {
  std::ostringstream s;
  s << n.type();
  return s.str();
}

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// Reads one table of the case: typed values with ranges and defaults (written back, so that the table
/// becomes the resolved case), and at the end every key it was not asked for is reported as unknown.
class TableReader {
 public:
  TableReader(toml::table& table, std::string path, Problems& problems)
      : table_(&table), path_(std::move(path)), problems_(&problems) {}

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  void problem(std::string_view key, std::string reason) const {
    problems_->push_back({key_path(key), std::move(reason)});
  }
  bool has(std::string_view key) {
    used_.insert(std::string(key));
    return table_->contains(key);
  }

  /// A number; `fallback` is the default (nullopt: required).
  Real number(std::string_view key, std::optional<Real> fallback, const Range& range = any_number) {
    const toml::node* node = find(key);
    if (node == nullptr) return missing(key, fallback, fallback.value_or(0));
    if (!node->is_number()) return wrong_type(key, *node, "a number", fallback.value_or(0));
    const double v =
        node->is_integer() ? static_cast<double>(*node->value<int64_t>()) : *node->value<double>();
    if (!range.contains(v)) problem(key, fmt::format("{} (got {:g})", range.describe(), v));
    return v;
  }

  long long integer(std::string_view key, std::optional<long long> fallback,
                    const Range& range = any_number) {
    const toml::node* node = find(key);
    if (node == nullptr) return missing(key, fallback, fallback.value_or(0));
    if (!node->is_integer()) return wrong_type(key, *node, "an integer", fallback.value_or(0));
    const long long v = *node->value<int64_t>();
    if (!range.contains(static_cast<double>(v)))
      problem(key, fmt::format("{} (got {})", range.describe(), v));
    return v;
  }

  /// Whether the key is given as an integer (for a key that takes a name or a number).
  bool holds_integer(std::string_view key) {
    const toml::node* node = find(key);
    return node != nullptr && node->is_integer();
  }

  bool boolean(std::string_view key, std::optional<bool> fallback) {
    const toml::node* node = find(key);
    if (node == nullptr) return missing(key, fallback, fallback.value_or(false));
    if (!node->is_boolean()) return wrong_type(key, *node, "true or false", fallback.value_or(false));
    return *node->value<bool>();
  }

  std::string text(std::string_view key, std::optional<std::string> fallback) {
    const toml::node* node = find(key);
    if (node == nullptr) return missing(key, fallback, fallback.value_or(""));
    if (!node->is_string()) return wrong_type(key, *node, "a string", fallback.value_or(""));
    return *node->value<std::string>();
  }

  /// A string that must be one of `options` (name -> value).
  template <class E>
  E choice(std::string_view key, std::optional<std::string> fallback,
           const std::vector<std::pair<std::string, E>>& options) {
    const std::string name = text(key, fallback);
    for (const auto& [n, e] : options)
      if (n == name) return e;
    if (table_->contains(key)) {
      std::string list;
      for (const auto& [n, e] : options) list += (list.empty() ? "\"" : ", \"") + n + "\"";
      problem(key, fmt::format("\"{}\" is not one of {}", name, list));
    }
    return options.front().second;
  }

  /// An array of exactly `size` numbers.
  std::vector<Real> numbers(std::string_view key, std::size_t size,
                            std::optional<std::vector<Real>> fallback) {
    const toml::node* node = find(key);
    std::vector<Real> zeros(size, 0);
    if (node == nullptr) {
      if (fallback) {
        toml::array a;
        for (Real v : *fallback) a.push_back(v);
        table_->insert_or_assign(key, std::move(a));
        return *fallback;
      }
      problem(key, "missing (required)");
      return zeros;
    }
    const auto* array = node->as_array();
    if (array == nullptr || array->size() != size ||
        !std::all_of(array->begin(), array->end(), [](const toml::node& e) { return e.is_number(); })) {
      problem(key, fmt::format("expected an array of {} numbers", size));
      return zeros;
    }
    std::vector<Real> out;
    for (const auto& e : *array) {
      const double v = e.is_integer() ? static_cast<double>(*e.value<int64_t>()) : *e.value<double>();
      if (!std::isfinite(v)) problem(key, "holds a value that is not finite");
      out.push_back(v);
    }
    return out;
  }

  /// A point or vector of `Dim` numbers [x, y(, z)].
  template <int Dim = 2>
  Vec<Dim> point(std::string_view key, std::type_identity_t<std::optional<Vec<Dim>>> fallback) {
    std::optional<std::vector<Real>> f;
    if (fallback) f = std::vector<Real>(fallback->data(), fallback->data() + Dim);
    const auto v = numbers(key, Dim, f);
    Vec<Dim> out;
    for (int d = 0; d < Dim; ++d) out[d] = v[d];
    return out;
  }

  /// An array of at least `min_size` points [[x, y], ...].
  std::vector<Vec<2>> points(std::string_view key, std::size_t min_size) {
    const toml::node* node = find(key);
    if (node == nullptr) {
      problem(key, "missing (required)");
      return {};
    }
    const auto* array = node->as_array();
    std::vector<Vec<2>> out;
    bool ok = array != nullptr && array->size() >= min_size;
    if (ok)
      for (const auto& e : *array) {
        const auto* pair = e.as_array();
        if (pair == nullptr || pair->size() != 2 || !(*pair)[0].is_number() || !(*pair)[1].is_number()) {
          ok = false;
          break;
        }
        auto num = [](const toml::node& n) {
          return n.is_integer() ? static_cast<double>(*n.value<int64_t>()) : *n.value<double>();
        };
        out.push_back({num((*pair)[0]), num((*pair)[1])});
      }
    if (!ok) problem(key, fmt::format("expected an array of at least {} points [x, y]", min_size));
    return out;
  }

  /// An array of numbers of any length; empty when missing.
  std::vector<Real> number_list(std::string_view key) {
    const toml::node* node = find(key);
    if (node == nullptr) return {};
    const auto* array = node->as_array();
    std::vector<Real> out;
    if (array == nullptr ||
        !std::all_of(array->begin(), array->end(), [](const toml::node& e) { return e.is_number(); })) {
      problem(key, "expected an array of numbers");
      return out;
    }
    for (const auto& e : *array)
      out.push_back(e.is_integer() ? static_cast<double>(*e.value<int64_t>()) : *e.value<double>());
    return out;
  }

  /// An array of strings; empty when missing.
  std::vector<std::string> texts(std::string_view key) {
    const toml::node* node = find(key);
    if (node == nullptr) return {};
    const auto* array = node->as_array();
    std::vector<std::string> out;
    if (array == nullptr ||
        !std::all_of(array->begin(), array->end(), [](const toml::node& e) { return e.is_string(); })) {
      problem(key, "expected an array of strings");
      return out;
    }
    for (const auto& e : *array) out.push_back(*e.value<std::string>());
    return out;
  }

  /// A sub-table (created when missing, so that its defaults appear in the resolved case).
  TableReader table(std::string_view key) {
    used_.insert(std::string(key));
    toml::node* node = table_->get(key);
    if (node == nullptr) node = table_->insert_or_assign(key, toml::table{}).first->second.as_table();
    if (!node->is_table()) {
      problem(key, fmt::format("expected a table, got {}", type_name(*node)));
      node = table_->insert_or_assign(key, toml::table{})
                 .first->second.as_table();  // read on, to report the rest
    }
    return TableReader(*node->as_table(), key_path(key), *problems_);
  }

  /// An array of tables ([[key]]); empty when missing.
  std::vector<TableReader> tables(std::string_view key) {
    used_.insert(std::string(key));
    std::vector<TableReader> out;
    toml::node* node = table_->get(key);
    if (node == nullptr) return out;
    auto* array = node->as_array();
    if (array == nullptr ||
        !std::all_of(array->begin(), array->end(), [](const toml::node& e) { return e.is_table(); })) {
      problem(key, "expected an array of tables ([[" + key_path(key) + "]])");
      return out;
    }
    for (std::size_t k = 0; k < array->size(); ++k)
      out.emplace_back(*(*array)[k].as_table(), fmt::format("{}[{}]", key_path(key), k), *problems_);
    return out;
  }

  /// Whether the key is a string among the options' names (nothing is reported).
  template <class E>
  bool holds_one_of(std::string_view key, const std::vector<std::pair<std::string, E>>& options) {
    const toml::node* node = find(key);
    if (node == nullptr || !node->is_string()) return false;
    const std::string name = *node->value<std::string>();
    return std::any_of(options.begin(), options.end(), [&](const auto& o) { return o.first == name; });
  }

  /// Takes every key of the table as read: after a mistake that decides what the others mean (an unknown
  /// type), so that they are not reported as unknown as well.
  void ignore_the_rest() {
    for (const auto& [k, v] : *table_) used_.insert(std::string(k.str()));
  }

  /// Keys that are valid under another choice of the table (a motion law's keys under another law): an
  /// unknown key among them is reported as belonging there, not as unknown.
  void elsewhere(std::string key, std::string where) {
    elsewhere_.emplace_back(std::move(key), std::move(where));
  }

  /// Reports every key of the table that was never asked for.
  void finish() const {
    for (const auto& [k, v] : *table_) {
      const std::string name(k.str());
      if (used_.contains(name)) continue;
      if (const auto other = std::find_if(elsewhere_.begin(), elsewhere_.end(),
                                          [&](const auto& e) { return e.first == name; });
          other != elsewhere_.end()) {
        problem(name, fmt::format("is not a key here: it belongs to {}", other->second));
        continue;
      }
      std::string best;
      std::size_t best_distance = 3;
      for (const auto& known : used_) {
        const std::size_t d = edit_distance(name, known);
        if (d < best_distance) best_distance = d, best = known;
      }
      problem(name,
              best.empty() ? "unknown key" : fmt::format("unknown key (did you mean '{}'?)", key_path(best)));
    }
  }

  void set(std::string_view key, const std::string& value) { table_->insert_or_assign(key, value); }
  void set(std::string_view key, bool value) { table_->insert_or_assign(key, value); }
  void set(std::string_view key, Real value) { table_->insert_or_assign(key, value); }
  void set_integer(std::string_view key, long long value) {
    table_->insert_or_assign(key, static_cast<int64_t>(value));
  }
  template <int Dim>
  void set_point(std::string_view key, const Vec<Dim>& v) {
    toml::array a;
    for (int d = 0; d < Dim; ++d) a.push_back(v[d]);
    table_->insert_or_assign(key, std::move(a));
  }

 private:
  const toml::node* find(std::string_view key) {
    used_.insert(std::string(key));
    return table_->get(key);
  }
  template <class T>
  T missing(std::string_view key, const std::optional<T>& fallback, T zero) {
    if (fallback) {
      table_->insert_or_assign(key, *fallback);
      return *fallback;
    }
    problem(key, "missing (required)");
    return zero;
  }
  template <class T>
  T wrong_type(std::string_view key, const toml::node& node, std::string_view expected, T zero) const {
    problem(key, fmt::format("expected {}, got {}", expected, type_name(node)));
    return zero;
  }

  toml::table* table_;
  std::string path_;
  Problems* problems_;
  std::set<std::string> used_;
  std::vector<std::pair<std::string, std::string>> elsewhere_;
};

/// Splits "a.b[2].c" into {"a", "b", "[2]", "c"}-like steps.
struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

inline std::optional<std::vector<PathStep>> parse_path(std::string_view path) {
  std::vector<PathStep> steps;
  std::size_t at = 0;
  while (at <= path.size()) {
    const std::size_t dot = path.find('.', at);
    std::string_view part =
        path.substr(at, dot == std::string_view::npos ? std::string_view::npos : dot - at);
    PathStep step;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string_view::npos) {
      if (part.back() != ']') return std::nullopt;
      const std::string digits(part.substr(bracket + 1, part.size() - bracket - 2));
      if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return std::nullopt;
      step.index = std::stoul(digits);
      part = part.substr(0, bracket);
    }
    if (part.empty()) return std::nullopt;
    step.key = std::string(part);
    steps.push_back(step);
    if (dot == std::string_view::npos) break;
    at = dot + 1;
  }
  return steps;
}

/// Applies one "--set key=value" to the parsed case; the value is TOML ("2e-4", "true", "[0, -9.81]",
/// "\"npcd\"") or, when it does not parse as TOML, a bare string ("P-PND-DF").
inline void apply_override(toml::table& root, const std::string& assignment, Problems& problems) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    problems.push_back({assignment, "an override must read key=value (for example time.dt=2e-4)"});
    return;
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const auto steps = parse_path(path);
  if (!steps) {
    problems.push_back({path, "not a dotted key path (for example time.dt or sensor[0].radius)"});
    return;
  }
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("value", text);
  }
  toml::table* table = &root;
  for (std::size_t k = 0; k < steps->size(); ++k) {
    const PathStep& step = (*steps)[k];
    const bool last = k + 1 == steps->size();
    if (step.index) {
      auto* array = table->get_as<toml::array>(step.key);
      if (array == nullptr || *step.index >= array->size() || !(*array)[*step.index].is_table() || last) {
        problems.push_back({path, fmt::format("'{}' has no table [{}] to override", step.key, *step.index)});
        return;
      }
      table = (*array)[*step.index].as_table();
      continue;
    }
    if (last) {
      table->insert_or_assign(step.key, *parsed.get("value"));
      return;
    }
    toml::node* next = table->get(step.key);
    if (next == nullptr) next = table->insert_or_assign(step.key, toml::table{}).first->second.as_table();
    if (!next->is_table()) {
      problems.push_back({path, fmt::format("'{}' is not a table", step.key)});
      return;
    }
    table = next->as_table();
  }
}

/// Names of sensors and walls: letters, digits, '_', '-' and '.' (a sensor's name is a CSV column).
inline bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
}

}  // namespace mps::io
