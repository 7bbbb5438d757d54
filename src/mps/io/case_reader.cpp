#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/core/error.hpp"
#include "mps/io/case.hpp"

namespace mps {

namespace {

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
const Range any_number{};
const Range positive{0, INFINITY, true, false};
const Range non_negative{0, INFINITY, false, false};
Range at_least(double v) {
  return {v, INFINITY, false, false};
}
Range between(double a, double b) {
  return {a, b, false, false};
}

std::string type_name(const toml::node& n) {
  std::ostringstream s;
  s << n.type();
  return s.str();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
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

  Vec<2> point(std::string_view key, std::optional<Vec<2>> fallback) {
    std::optional<std::vector<Real>> f;
    if (fallback) f = std::vector<Real>{(*fallback)[0], (*fallback)[1]};
    const auto v = numbers(key, 2, f);
    return {v[0], v[1]};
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

  /// Reports every key of the table that was never asked for.
  void finish() const {
    for (const auto& [k, v] : *table_) {
      const std::string name(k.str());
      if (used_.contains(name)) continue;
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
  void set_point(std::string_view key, const Vec<2>& v) {
    toml::array a;
    a.push_back(v[0]);
    a.push_back(v[1]);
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
};

/// Splits "a.b[2].c" into {"a", "b", "[2]", "c"}-like steps.
struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

std::optional<std::vector<PathStep>> parse_path(std::string_view path) {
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
void apply_override(toml::table& root, const std::string& assignment, Problems& problems) {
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
bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
}

const std::vector<std::string> scheme_names{"O-PND",    "P-PND",       "O-PND-DF",
                                            "P-PND-DF", "O-PND-DF-HG", "P-PND-DF-HG"};

struct SchemeParts {
  DensityTerm density;
  bool divergence_free;
  GradientMethod gradient;
};

SchemeParts parts_of(const std::string& scheme) {
  return {scheme[0] == 'P' ? DensityTerm::proposed : DensityTerm::original,
          scheme.find("-DF") != std::string::npos,
          scheme.ends_with("-HG") ? GradientMethod::corrected : GradientMethod::zeroth_order};
}

std::string name_of(const SchemeParts& s) {
  std::string name = s.density == DensityTerm::proposed ? "P-PND" : "O-PND";
  if (s.divergence_free) name += "-DF";
  if (s.gradient == GradientMethod::corrected) name += "-HG";
  return name;
}

const std::vector<std::pair<std::string, DensityTerm>> density_terms{{"original", DensityTerm::original},
                                                                     {"proposed", DensityTerm::proposed}};
const std::vector<std::pair<std::string, GradientMethod>> gradients{
    {"zeroth-order", GradientMethod::zeroth_order}, {"corrected", GradientMethod::corrected}};

void read_pressure(TableReader& r, Case& c) {
  auto& step = c.run.step;
  std::optional<std::string> scheme;
  if (r.has("scheme")) {
    scheme = r.text("scheme", std::nullopt);
    if (std::find(scheme_names.begin(), scheme_names.end(), *scheme) == scheme_names.end()) {
      std::string list;
      for (const auto& n : scheme_names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
      r.problem("scheme", fmt::format("\"{}\" is not one of {}", *scheme, list));
      scheme.reset();
    }
  }
  // a case that names no scheme gets the paper's recommended P-PND-DF-HG (docs/case-format.md)
  const SchemeParts defaults =
      scheme ? parts_of(*scheme) : SchemeParts{DensityTerm::proposed, true, GradientMethod::corrected};
  const bool given_density = r.has("density_term"), given_df = r.has("divergence_free"),
             given_gradient = r.has("gradient");
  SchemeParts parts;
  parts.density = r.choice(
      "density_term", defaults.density == DensityTerm::proposed ? "proposed" : "original", density_terms);
  parts.divergence_free = r.boolean("divergence_free", defaults.divergence_free);
  parts.gradient = r.choice(
      "gradient", defaults.gradient == GradientMethod::corrected ? "corrected" : "zeroth-order", gradients);
  if (scheme) {
    const std::string why = fmt::format("contradicts scheme \"{}\"", *scheme);
    if (given_density && parts.density != defaults.density) r.problem("density_term", why);
    if (given_df && parts.divergence_free != defaults.divergence_free) r.problem("divergence_free", why);
    if (given_gradient && parts.gradient != defaults.gradient) r.problem("gradient", why);
  }
  c.scheme = name_of(parts);
  if (std::find(scheme_names.begin(), scheme_names.end(), c.scheme) != scheme_names.end())
    r.set("scheme", c.scheme);
  step.source.density_term = parts.density;
  step.source.divergence_free = parts.divergence_free;
  step.gradient.method = parts.gradient;
  step.gradient.min_eigenvalue = r.number("gradient_min_eigenvalue", 0.85, between(0, 2));
  step.source.gamma = r.number("gamma", 0.01, positive);
  step.source.c_s = r.number("c_s", 2.0, positive);
  step.alpha = r.number("alpha", 1e-8, non_negative);
  step.solver.method = r.choice<SolverMethod>("solver", "cg-two-level",
                                              {{"cg-two-level", SolverMethod::cg_two_level},
                                               {"cg-jacobi", SolverMethod::cg_jacobi},
                                               {"eigen-cg-jacobi", SolverMethod::eigen_cg_jacobi}});
  step.solver.coarse_cell = r.number("coarse_cell", 4.0, at_least(2.0));
  step.solver.coarse_reuse = static_cast<Index>(r.integer("coarse_reuse", 10, between(1, 1000)));
  step.solver.tolerance = r.number("tolerance", 1e-8, Range{0, 1, true, true});
  step.solver.max_iterations = static_cast<Index>(r.integer("max_iterations", 4000, between(1, 1e7)));
}

void read_sensor(TableReader r, Case& c, std::set<std::string>& names) {
  Sensor<2> s;
  const Real l0 = c.run.step.spacing;
  s.name = r.text("name", std::nullopt);
  if (r.has("name")) {
    if (!valid_name(s.name))
      r.problem("name", "use letters, digits, '_', '-' and '.' only (it becomes a CSV column)");
    else if (s.name == "t")
      r.problem("name", "\"t\" is the time column");
    else if (!names.insert(s.name).second)
      r.problem("name", fmt::format("\"{}\" is used by another sensor", s.name));
  }
  enum class Type { pressure, water_level, front, fluid_speed };
  const Type type = r.choice<Type>("type", std::nullopt,
                                   {{"pressure", Type::pressure},
                                    {"water_level", Type::water_level},
                                    {"front", Type::front},
                                    {"fluid_speed", Type::fluid_speed}});
  switch (type) {
    case Type::pressure: {
      PressureProbe<2> probe;
      const bool disc = r.has("position"), box = r.has("min") || r.has("max");
      if (disc == box) {
        r.problem("position", "give either position (with radius) for a disc or min and max for a box");
        break;
      }
      probe.is_box = box;
      if (disc) {
        probe.center = r.point("position", std::nullopt);
        probe.radius = r.number("radius", 2.0 * l0, positive);
      } else {
        probe.lower = r.point("min", std::nullopt);
        probe.upper = r.point("max", std::nullopt);
        if ((probe.upper.array() <= probe.lower.array()).any())
          r.problem("max", "must be greater than min in every component");
      }
      s.kind = probe;
      break;
    }
    case Type::water_level: {
      WaterLevelGauge<2> g;
      g.position[0] = r.number("x", std::nullopt);
      g.half_width = r.number("half_width", l0, positive);
      g.max_gap = r.number("max_gap", 2.0 * l0, positive);
      g.datum = r.number("datum", 0.0);
      s.kind = g;
      break;
    }
    case Type::front: {
      FrontSensor<2> f;
      f.origin = r.point("origin", Vec<2>::Zero());
      const Vec<2> d = r.point("direction", Vec<2>::UnitX());
      if (!(d.norm() > 0))
        r.problem("direction", "must not be zero");
      else
        f.direction = d.normalized();
      s.kind = f;
      break;
    }
    case Type::fluid_speed: {
      s.kind = FluidSpeedSensor{r.choice<bool>("statistic", "rms", {{"rms", false}, {"max", true}})};
      break;
    }
  }
  r.finish();
  c.run.sensors.push_back(std::move(s));
}

void read_geometry(TableReader g, Case& c) {
  auto fluid = g.tables("fluid");
  if (fluid.empty()) g.problem("fluid", "missing: a case needs at least one [[geometry.fluid]] block");
  for (auto& f : fluid) {
    f.choice<int>("type", "rectangle", {{"rectangle", 0}});
    FluidRectangle block{f.point("min", std::nullopt), f.point("max", std::nullopt),
                         f.boolean("clip_to_walls", false)};
    if ((block.upper.array() <= block.lower.array()).any())
      f.problem("max", "must be greater than min in every component");
    f.finish();
    c.geometry.fluid.push_back(block);
  }
  std::set<std::string> wall_names;
  auto walls = g.tables("wall");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    auto& w = walls[k];
    WallSurface<2> surface;
    surface.key = fmt::format("geometry.wall[{}]", k);
    if (w.has("name")) {
      surface.name = w.text("name", std::nullopt);
      if (!valid_name(surface.name))
        w.problem("name", "use letters, digits, '_', '-' and '.' only");
      else if (!wall_names.insert(surface.name).second)
        w.problem("name", fmt::format("\"{}\" is used by another wall", surface.name));
    }
    enum class Shape { box, polyline };
    const Shape shape =
        w.choice<Shape>("type", std::nullopt, {{"box", Shape::box}, {"polyline", Shape::polyline}});
    const int wall_layers = static_cast<int>(w.integer("wall_layers", 1, between(1, 10)));
    const int dummy_layers = static_cast<int>(w.integer("dummy_layers", 2, between(0, 10)));
    WallPolyline line;
    if (shape == Shape::box) {
      const Vec<2> lower = w.point("min", std::nullopt), upper = w.point("max", std::nullopt);
      if ((upper.array() <= lower.array()).any())
        w.problem("max", "must be greater than min in every component");
      line = box_wall(lower, upper, w.boolean("open_top", true), wall_layers, dummy_layers);
    } else {
      line.points = w.points("points", 2);
      line.closed = w.boolean("closed", false);
      line.solid_on_right = w.choice<bool>("solid_side", "right", {{"right", true}, {"left", false}});
      line.wall_layers = wall_layers;
      line.dummy_layers = dummy_layers;
      for (std::size_t v = 0; v + 1 < line.points.size(); ++v)
        if (!((line.points[v + 1] - line.points[v]).norm() > 0)) {
          w.problem("points", fmt::format("points {} and {} coincide", v, v + 1));
          break;
        }
    }
    w.finish();
    surface.points = line.points;
    surface.closed = line.closed;
    surface.solid_on_right = line.solid_on_right;
    c.run.walls.push_back(std::move(surface));
    c.geometry.walls.push_back(line);
  }
  g.finish();
}

}  // namespace

Case load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string(), fmt::format("line {}, column {}: {}", e.source().begin.line,
                                                e.source().begin.column, e.description()));
  }
  Problems problems;
  for (const auto& o : overrides) apply_override(root, o, problems);
  if (!problems.empty()) throw InputError(problems);

  Case c;
  c.source = file;
  TableReader top(root, "", problems);
  {
    TableReader r = top.table("case");
    c.name = r.text("name", file.stem().string());
    c.description = r.text("description", "");
    c.dimension = static_cast<int>(r.integer("dimension", 2, between(2, 3)));
    if (c.dimension == 3)
      r.problem("dimension", "3D cases are not supported yet: the geometry builders are 2D");
    r.finish();
  }
  auto& step = c.run.step;
  {
    TableReader r = top.table("particles");
    step.spacing = r.number("spacing", std::nullopt, positive);
    r.finish();
  }
  const Real l0 = step.spacing > 0 ? step.spacing : 1;
  {
    TableReader r = top.table("fluid");
    step.density = r.number("density", 1000.0, positive);
    step.kinematic_viscosity = r.number("kinematic_viscosity", 1e-6, non_negative);
    const auto g = r.numbers("gravity", 2, std::vector<Real>{0.0, -9.81});
    step.gravity = Vec<2>(g[0], g[1]);
    r.finish();
  }
  {
    TableReader r = top.table("time");
    auto& t = c.run.time;
    t.dt = r.number("dt", std::nullopt, positive);
    t.end = r.number("end", std::nullopt, positive);
    if (t.dt > 0 && t.end > 0 && t.end < t.dt)
      r.problem("end", fmt::format("is shorter than one time step dt = {:g} s", t.dt));
    t.output_interval = r.number("output_interval", t.end > 0 ? t.end / 20 : 0.05, non_negative);
    t.sensor_interval = r.number("sensor_interval", 0.0, non_negative);
    step.dt = t.dt > 0 ? t.dt : 1;
    r.finish();
  }
  {
    TableReader r = top.table("mps");
    const Range radius = at_least(1.0);
    step.radii.number_density = r.number("number_density_radius", 2.1, radius);
    step.radii.gradient = r.number("gradient_radius", 2.1, radius);
    step.radii.divergence = r.number("divergence_radius", 2.1, radius);
    step.radii.laplacian = r.number("laplacian_radius", 4.0, radius);
    step.neighbor_skin = r.number("neighbor_skin", 0.4, between(0, 2));
    r.finish();
  }
  {
    TableReader r = top.table("pressure");
    read_pressure(r, c);
    r.finish();
  }
  {
    TableReader r = top.table("free_surface");
    auto& fs = step.free_surface;
    fs.method = r.choice<FreeSurfaceMethod>(
        "method", "npcd",
        {{"number-density", FreeSurfaceMethod::number_density}, {"npcd", FreeSurfaceMethod::npcd}});
    fs.beta = r.number("beta", c.dimension == 3 ? 0.98 : 0.97, Range{0, 1, true, false});
    fs.npcd_delta = r.number("npcd_delta", 0.2, positive);
    fs.npcd_min_density = r.number("npcd_min_density", 0.9, between(0, 1));
    fs.npcd_min_neighbors =
        static_cast<Index>(r.integer("npcd_min_neighbors", c.dimension == 3 ? 22 : 8, between(1, 1000)));
    r.finish();
  }
  {
    TableReader r = top.table("collision");
    auto& col = step.collision;
    col.enabled = r.boolean("enabled", true);
    col.distance = r.number("distance", 0.8, Range{0, 1, true, false});
    col.restitution = r.number("restitution", 0.2, between(0, 1));
    if (col.distance > step.radii.number_density)
      r.problem("distance", "must not exceed mps.number_density_radius");
    r.finish();
  }
  {
    TableReader r = top.table("settling");
    auto& s = c.run.settling;
    s.method = r.choice<SettlingMethod>("method", "none",
                                        {{"none", SettlingMethod::none},
                                         {"gravity-ramp", SettlingMethod::gravity_ramp},
                                         {"damping", SettlingMethod::damping}});
    s.duration = r.number("duration", 0.0, non_negative);
    if (s.method != SettlingMethod::none && !(s.duration > 0))
      r.problem("duration", "must be greater than 0 when a settling method is set");
    s.relaxation_time = r.number("relaxation_time", s.duration > 0 ? s.duration / 10 : 0.01, positive);
    r.finish();
  }
  std::optional<Vec<2>> domain_lower, domain_upper;
  std::optional<Real> speed_bound, max_speed;
  Real margin = 0;
  {
    TableReader r = top.table("domain");
    if (r.has("min")) domain_lower = r.point("min", std::nullopt);
    if (r.has("max")) domain_upper = r.point("max", std::nullopt);
    if (r.has("speed_bound")) speed_bound = r.number("speed_bound", std::nullopt, positive);
    if (r.has("max_speed")) max_speed = r.number("max_speed", std::nullopt, positive);
    margin = r.number("margin", 0.5, non_negative);
    c.run.domain.max_lost_fraction = r.number("max_lost_fraction", 0.01, between(0, 1));
    r.finish();
    if (domain_lower && domain_upper && (domain_upper->array() <= domain_lower->array()).any())
      problems.push_back({"domain.max", "must be greater than domain.min in every component"});
  }
  {
    TableReader r = top.table("output");
    c.output.snapshots = r.boolean("snapshots", true);
    r.finish();
  }
  read_geometry(top.table("geometry"), c);
  {
    std::set<std::string> names;
    auto sensors = top.tables("sensor");
    for (auto& s : sensors) read_sensor(s, c, names);
  }
  top.finish();
  if (!problems.empty()) throw InputError(problems);

  // geometry -> particles, then what depends on them
  c.particles = build_particles(c.geometry, l0);
  Vec<2> lower = Vec<2>::Constant(INFINITY), upper = Vec<2>::Constant(-INFINITY);
  for (const auto& x : c.particles.position) lower = lower.cwiseMin(x), upper = upper.cwiseMax(x);
  const Vec<2> extent = (upper - lower).cwiseMax(Vec<2>::Constant(l0));
  c.run.domain.lower = domain_lower.value_or(lower - margin * extent);
  c.run.domain.upper = domain_upper.value_or(upper + margin * extent);
  for (const auto& x : c.particles.position)
    if ((x.array() < c.run.domain.lower.array()).any() || (x.array() > c.run.domain.upper.array()).any()) {
      problems.push_back(
          {"domain", fmt::format("particle at ({:.6g}, {:.6g}) m starts outside the domain", x[0], x[1])});
      break;
    }
  const auto inside = [&](const Vec<2>& x) {
    return (x.array() >= c.run.domain.lower.array()).all() && (x.array() <= c.run.domain.upper.array()).all();
  };
  for (std::size_t k = 0; k < c.run.sensors.size(); ++k) {
    const auto& kind = c.run.sensors[k].kind;
    std::optional<std::pair<std::string, Vec<2>>> where;
    if (const auto* probe = std::get_if<PressureProbe<2>>(&kind))
      where = probe->is_box ? std::pair{std::string("min"), probe->lower}
                            : std::pair{std::string("position"), probe->center};
    if (const auto* gauge = std::get_if<WaterLevelGauge<2>>(&kind))
      where = std::pair{std::string("x"), Vec<2>(gauge->position[0], c.run.domain.lower[1])};
    if (where && !inside(where->second))
      problems.push_back({fmt::format("sensor[{}].{}", k, where->first), "lies outside the domain"});
  }
  // the speed bound: three times the free-fall speed over the height of the water, sqrt(2 g H)
  {
    Real low = INFINITY, high = -INFINITY;
    for (Index i = 0; i < c.particles.size(); ++i)
      if (c.particles.kind[i] == ParticleKind::fluid)
        low = std::min(low, c.particles.position[i][1]), high = std::max(high, c.particles.position[i][1]);
    const Real height = high > low ? high - low + l0 : l0;
    const Real free_fall = std::sqrt(2 * step.gravity.norm() * height);
    c.run.domain.speed_bound = speed_bound.value_or(free_fall > 0 ? 3 * free_fall : INFINITY);
    c.run.domain.max_speed = max_speed.value_or(10 * c.run.domain.speed_bound);
    if (c.run.domain.max_speed < c.run.domain.speed_bound)
      problems.push_back({"domain.max_speed", fmt::format("must be at least domain.speed_bound ({:g} m/s)",
                                                          c.run.domain.speed_bound)});
  }
  {
    TableReader r = top.table("domain");
    r.set_point("min", c.run.domain.lower);
    r.set_point("max", c.run.domain.upper);
    r.set("speed_bound", c.run.domain.speed_bound);
    r.set("max_speed", c.run.domain.max_speed);
  }
  if (!problems.empty()) throw InputError(problems);

  std::ostringstream toml_text, json_text;
  toml_text << toml::toml_formatter{root};
  json_text << toml::json_formatter{root};
  c.resolved_toml = toml_text.str();
  c.resolved_json = json_text.str();
  return c;
}

}  // namespace mps
