/// The case file: sections read in order, overrides applied first, every problem collected, then the
/// particles built and what depends on them checked.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/cases/wall_motion_check.hpp"
#include "mps/core/error.hpp"
#include "mps/io/case.hpp"
#include "mps/io/case_sections.hpp"

namespace mps {

namespace io {

namespace {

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

}  // namespace

template <int Dim>
void read_pressure(TableReader& r, Case<Dim>& c) {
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
  step.gradient.min_eigenvalue = r.number("gradient_min_eigenvalue", 0.05, between(0, 2));
  step.gradient.surface_fallback = r.boolean("gradient_surface_fallback", true);
  // 3D: the particle's own pressure. With the neighbours' minimum the gradient gains (P_i - Phat_i) C_i sum_j
  // r_ij / |r_ij|^2 w_ij, which averages to nothing where the neighbours stand evenly round a particle but
  // held the top rows of 3D still water up, whose neighbours all lie below: the pressure fell 12 to 21% short
  // of hydrostatic (docs/validation.md, "3D still water")
  step.gradient.reference =
      r.choice<GradientReference>("gradient_reference", Dim == 3 ? "own" : "minimum",
                                  {{"minimum", GradientReference::minimum}, {"own", GradientReference::own}});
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

template void read_pressure<2>(TableReader&, Case<2>&);
template void read_pressure<3>(TableReader&, Case<3>&);

}  // namespace io

using namespace io;

namespace {

/// Most particles a case may have: a 2D case of 20 million particles needs some 18 GB, a 3D one 35 GB
/// (estimated_memory_bytes).
constexpr double kMaxParticles = 2e7;

/// An upper bound of the particles a geometry makes at spacing l0: its fluid blocks and the boxes around its
/// bodies by area, its walls by length and layers (overlaps counted twice).
double estimated_particles(const Geometry<2>& g, Real l0) {
  double n = 0;
  for (const auto& f : g.fluid) n += ((f.upper - f.lower).array() / l0 + 1).abs().prod();
  for (const auto& w : g.walls) {
    double length = 0;
    for (std::size_t k = 0; k + 1 < w.points.size(); ++k) length += (w.points[k + 1] - w.points[k]).norm();
    if (w.closed && w.points.size() > 2) length += (w.points.front() - w.points.back()).norm();
    const double layers = w.wall_layers + w.dummy_layers;
    n += (length / l0 + 4 * layers) * layers;
  }
  for (const auto& b : g.bodies) {
    Vec<2> lower = Vec<2>::Constant(INFINITY), upper = Vec<2>::Constant(-INFINITY);
    for (const auto& x : b.outline) lower = lower.cwiseMin(x), upper = upper.cwiseMax(x);
    if (!b.outline.empty()) n += ((upper - lower).array() / l0 + 1).prod();
  }
  return n;
}

/// The same for a 3D geometry: its fluid boxes by volume, its walls by the volume of their layers.
double estimated_particles(const Geometry<3>& g, Real l0) {
  double n = 0;
  for (const auto& f : g.fluid) n += ((f.upper - f.lower).array() / l0 + 1).abs().prod();
  for (const auto& w : g.walls) {
    const double layers = w.wall_layers + w.dummy_layers;
    const Vec<3> outer = (w.upper - w.lower).array().abs() / l0 + 2 * layers + 1;
    if (!w.profile.points.empty()) {  // a profile: its length and span, by its layers
      const auto& x = w.profile.points;
      double length = w.profile.closed ? (x.front() - x.back()).norm() : 0;
      for (std::size_t k = 0; k + 1 < x.size(); ++k) length += (x[k + 1] - x[k]).norm();
      n += (length / l0 + 4 * layers) * layers * ((w.upper[1] - w.lower[1]) / l0 + 1);
      continue;
    }
    n += w.obstacle ? ((w.upper - w.lower).array().abs() / l0 + 1).prod()
                    : outer.prod() - (outer.array() - 2 * layers).prod();
  }
  return n;
}

/// "(x, y)" or "(x, y, z)" with 6 significant digits.
template <int Dim>
std::string point_text(const Vec<Dim>& x) {
  std::string text = "(";
  for (int d = 0; d < Dim; ++d) text += fmt::format("{}{:.6g}", d ? ", " : "", x[d]);
  return text + ")";
}

}  // namespace

AnyCase load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error))
    throw InputError(file.string(), "is a folder, not a case file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot be opened for reading (missing, or no permission)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), "could not be read to its end");
  return load_case_text(text.str(), file, overrides);
}

namespace {

/// The case of dimension Dim from its parsed (and overridden) file: the sections read in order, every
/// problem collected, then the particles built and what depends on them checked.
template <int Dim>
Case<Dim> read_case(toml::table& root, const std::filesystem::path& file) {
  Problems problems;
  Case<Dim> c;
  c.source = file;
  TableReader top(root, "", problems);
  {
    TableReader r = top.table("case");
    c.name = r.text("name", file.stem().string());
    c.description = r.text("description", "");
    r.integer("dimension", 2, between(2, 3));
    r.finish();
  }
  auto& step = c.run.step;
  Real jitter = 0;
  long long jitter_seed = 1;
  {
    TableReader r = top.table("particles");
    step.spacing = r.number("spacing", std::nullopt, positive);
    jitter = r.number("jitter", 0.0, non_negative);
    jitter_seed = r.integer("seed", 1, between(0, 9.0e15));
    if (step.spacing > 0 && jitter > 0.1 * step.spacing)
      r.problem("jitter", fmt::format("must be at most 0.1 l0 = {:g} m (it perturbs the start, it does not "
                                      "disorder the lattice)",
                                      0.1 * step.spacing));
    r.finish();
  }
  const Real l0 = step.spacing > 0 ? step.spacing : 1;
  {
    TableReader r = top.table("fluid");
    step.density = r.number("density", 1000.0, positive);
    step.kinematic_viscosity = r.number("kinematic_viscosity", 1e-6, non_negative);
    Vec<Dim> down = Vec<Dim>::Zero();
    down[Dim - 1] = -9.81;
    step.gravity = r.point<Dim>("gravity", down);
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
    t.output_times = r.number_list("output_times");
    std::sort(t.output_times.begin(), t.output_times.end());
    for (Real v : t.output_times)
      if (!(v >= 0 && v <= t.end)) {
        r.problem("output_times", fmt::format("{:g} s is not between 0 and time.end = {:g} s", v, t.end));
        break;
      }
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
    fs.pressure = r.choice<SurfacePressure>("pressure", "zero",
                                            {{"zero", SurfacePressure::zero},
                                             {"extrapolated", SurfacePressure::extrapolated},
                                             {"hydrostatic", SurfacePressure::hydrostatic}});
    fs.beta = r.number("beta", Dim == 3 ? 0.98 : 0.97, Range{0, 1, true, false});
    fs.npcd_delta = r.number("npcd_delta", 0.2, positive);
    fs.npcd_min_density = r.number("npcd_min_density", 0.9, between(0, 1));
    fs.npcd_min_neighbors =
        static_cast<Index>(r.integer("npcd_min_neighbors", Dim == 3 ? 22 : 8, between(1, 1000)));
    r.finish();
  }
  {
    TableReader r = top.table("collision");
    auto& col = step.collision;
    col.enabled = r.boolean("enabled", true);
    col.distance = r.number("distance", 0.8, Range{0, 1, true, false});
    col.restitution = r.number("restitution", 0.2, between(0, 1));
    col.passes = static_cast<int>(r.integer("passes", 4, between(1, 100)));
    if (col.distance > step.radii.number_density)
      r.problem("distance", "must not exceed mps.number_density_radius");
    r.finish();
  }
  {
    TableReader r = top.table("shifting");
    step.shifting.coefficient = r.number("coefficient", 0.0, non_negative);
    step.shifting.limit = r.number("limit", 0.1, Range{0, 1, true, false});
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
  std::optional<Vec<Dim>> domain_lower, domain_upper;
  std::optional<Real> speed_bound, max_speed;
  Real margin = 0;
  {
    TableReader r = top.table("domain");
    if (r.has("min")) domain_lower = r.point<Dim>("min", std::nullopt);
    if (r.has("max")) domain_upper = r.point<Dim>("max", std::nullopt);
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
    c.output.plot = r.boolean("plot", true);
    c.run.time.checkpoint_interval = r.number("checkpoint_every", 0.0, non_negative);
    c.run.time.checkpoint_wall_interval = r.number("checkpoint_wall_interval", 600.0, non_negative);
    r.finish();
  }
  read_geometry(top.table("geometry"), c);
  {
    std::set<std::string> names;
    auto bodies = top.tables("body");
    for (std::size_t k = 0; k < bodies.size(); ++k) {
      if constexpr (Dim == 2) {
        read_body(bodies[k], c, names);
      } else {
        problems.push_back(
            {fmt::format("body[{}]", k),
             "floating bodies are 2D only so far (3D bodies come with the six-degree-of-freedom "
             "step): remove the [[body]] tables or set case.dimension = 2"});
        bodies[k].ignore_the_rest();
      }
    }
  }
  {
    std::set<std::string> names;
    for (auto& z : top.tables("damping_zone")) {
      DampingZone<Dim> zone;
      if (z.has("name")) {
        zone.name = z.text("name", std::nullopt);
        check_name(z, zone.name, names, "damping zone");
      }
      zone.start = z.point<Dim>("start", std::nullopt);
      zone.end = z.point<Dim>("end", std::nullopt);
      if (z.has("start") && z.has("end") && !((zone.end - zone.start).norm() > 0))
        z.problem("end", "must differ from start (the zone runs from start to end)");
      zone.rate = z.number("rate", 10.0, positive);
      z.finish();
      step.damping_zones.push_back(zone);
    }
  }
  {
    std::set<std::string> names;
    auto sensors = top.tables("sensor");
    for (auto& s : sensors) read_sensor(s, c, names);
  }
  top.finish();
  if (!problems.empty()) throw InputError(problems);

  // geometry -> particles, then what depends on them; first an upper bound of their number, so that a spacing
  // far too fine for the tank is refused before the memory runs out
  const double estimate = estimated_particles(c.geometry, l0);
  if (!(estimate <= kMaxParticles))
    throw InputError(
        "particles.spacing",
        fmt::format("l0 = {:g} m gives about {:.3g} particles, more than the {:.3g} a case may have "
                    "(some {:.0f} GB); use a larger spacing",
                    l0, estimate, kMaxParticles, estimated_memory_bytes(Dim, kMaxParticles) / 1e9));
  c.particles = build_particles(c.geometry, l0);
  // a perturbed start, to measure how much a chaotic flow's figures change with rounding-sized differences:
  // every fluid particle moved by up to `jitter` in each direction, from a 64-bit Mersenne Twister of `seed`
  // (its raw 53-bit output, the same on every platform)
  if (jitter > 0) {
    std::mt19937_64 random(static_cast<std::uint64_t>(jitter_seed));
    const auto uniform = [&] { return static_cast<Real>(random() >> 11) * 0x1.0p-53 * 2 - 1; };
    for (Index i = 0; i < c.particles.size(); ++i)
      if (c.particles.kind[i] == ParticleKind::fluid)
        for (int d = 0; d < Dim; ++d) c.particles.position[i][d] += jitter * uniform();
  }
  for (std::size_t b = 0; b < c.bodies.size(); ++b)
    for (Index i = 0; i < c.particles.size(); ++i)
      c.bodies[b].particles += c.particles.kind[i] == ParticleKind::rigid && c.particles.group[i] == Index(b);
  Vec<Dim> lower = Vec<Dim>::Constant(INFINITY), upper = Vec<Dim>::Constant(-INFINITY);
  for (const auto& x : c.particles.position) lower = lower.cwiseMin(x), upper = upper.cwiseMax(x);
  const Vec<Dim> extent = (upper - lower).cwiseMax(Vec<Dim>::Constant(l0));
  c.run.domain.lower = domain_lower.value_or(lower - margin * extent);
  c.run.domain.upper = domain_upper.value_or(upper + margin * extent);
  for (const auto& x : c.particles.position)
    if ((x.array() < c.run.domain.lower.array()).any() || (x.array() > c.run.domain.upper.array()).any()) {
      problems.push_back(
          {"domain", fmt::format("particle at {} m starts outside the domain", point_text<Dim>(x))});
      break;
    }
  const auto inside = [&](const Vec<Dim>& x) {
    return (x.array() >= c.run.domain.lower.array()).all() && (x.array() <= c.run.domain.upper.array()).all();
  };
  for (std::size_t k = 0; k < c.run.sensors.size(); ++k) {
    const auto& kind = c.run.sensors[k].kind;
    std::optional<std::pair<std::string, Vec<Dim>>> where;
    if (const auto* probe = std::get_if<PressureProbe<Dim>>(&kind))
      where = probe->is_box ? std::pair{std::string("min"), probe->lower}
                            : std::pair{std::string("position"), probe->center};
    if (const auto* gauge = std::get_if<WaterLevelGauge<Dim>>(&kind)) {
      Vec<Dim> foot = gauge->position;
      foot[Dim - 1] = c.run.domain.lower[Dim - 1];
      where = std::pair{std::string(Dim == 2 ? "x" : "position"), foot};
    }
    if (where && !inside(where->second))
      problems.push_back({fmt::format("sensor[{}].{}", k, where->first), "lies outside the domain"});
  }
  // the wall sensors' particles, from the particles as built
  for (std::size_t k = 0; k < c.run.sensors.size(); ++k)
    if (const std::string why = prepare<Dim>(c.run.sensors[k], c.particles, c.run.walls, l0); !why.empty())
      problems.push_back({fmt::format("sensor[{}]", k), why});
  // what each sensor reads, and those dry at the start (a probe above the still water is, a probe on the
  // dry side of a wall always is)
  if (problems.empty())
    for (std::size_t k = 0; k < c.run.sensors.size(); ++k) {
      const auto& sensor = c.run.sensors[k];
      SensorFacts facts{sensor.name, std::string(unit_of(sensor)),
                        describe<Dim>(sensor, c.run.walls, c.run.bodies),
                        fluid_in_region(sensor, c.particles)};
      if (facts.fluid_at_start == 0)
        c.notes.push_back(
            {fmt::format("sensor[{}]", k),
             fmt::format(
                 "'{}' is dry at t = 0: no fluid in the region it reads ({}); it reads {} until water "
                 "reaches it{}",
                 sensor.name, facts.place,
                 std::holds_alternative<WaterLevelGauge<Dim>>(sensor.kind) ? "nan" : "0",
                 std::holds_alternative<WallPressureProbe<Dim>>(sensor.kind)
                     ? (Dim == 2
                            ? " (a face behind a wave maker, or the wrong face, stays dry: normal = [nx, ny] "
                              "chooses the face)"
                            : " (a face the water has not reached yet, or the wrong face: normal = [nx, ny, "
                              "nz] chooses the face)")
                     : "")});
      c.sensors.push_back(std::move(facts));
    }
  // the proposed terms' delta_t = l0 / c_s where still water matters (a floating body, a wave maker's tank):
  // at l0 = 0.005 m the default c_s = 2 m/s (2.5 ms) stirred still water to 6.1 cm/s and sank the Hadzic box
  // 22% deep, and put crests on the flap tank's flat water, where c_s = 1 m/s (5 ms, the paper's delta_t at
  // its l0 = 0.01 m) kept it at 1.4 cm/s (docs/validation.md, "Floating bodies")
  if (step.source.density_term == DensityTerm::proposed && (!c.bodies.empty() || !c.wave_makers.empty())) {
    const Real delta_t = l0 / step.source.c_s;
    if (delta_t < 4e-3)
      c.warnings.push_back(
          {"pressure.c_s",
           fmt::format(
               "c_s = {:g} m/s at l0 = {:g} m makes delta_t = l0 / c_s = {:.3g} ms: at l0 = 0.005 m the "
               "docs found c_s = 2 m/s (2.5 ms) to stir still water (6.1 cm/s against 1.4 cm/s) and sink a "
               "floating box 22% deep; c_s = {:.3g} m/s keeps the paper's delta_t of 5 ms "
               "(docs/validation.md, \"Floating bodies\")",
               step.source.c_s, l0, 1e3 * delta_t, l0 / 5e-3)});
  }
  // the wave makers' motions against the tank, over the whole run
  if constexpr (Dim == 2)
    for (auto& problem : check_wall_motions(c.particles, c.run.walls, c.run.time.end, l0))
      problems.push_back(std::move(problem));
  // the speed bound: three times the free-fall speed over the height of the water, sqrt(2 g H)
  {
    Real low = INFINITY, high = -INFINITY;
    for (Index i = 0; i < c.particles.size(); ++i)
      if (c.particles.kind[i] == ParticleKind::fluid)
        low = std::min(low, c.particles.position[i][Dim - 1]),
        high = std::max(high, c.particles.position[i][Dim - 1]);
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
    r.set_point<Dim>("min", c.run.domain.lower);
    r.set_point<Dim>("max", c.run.domain.upper);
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

}  // namespace

AnyCase load_case_text(std::string_view text, const std::filesystem::path& file,
                       const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string(), fmt::format("line {}, column {}: {}", e.source().begin.line,
                                                e.source().begin.column, e.description()));
  }
  Problems problems;
  for (const auto& o : overrides) apply_override(root, o, problems);
  if (!problems.empty()) throw InputError(problems);
  // the dimension first: it chooses the reader of every section below (its range is checked there)
  long long dimension = 2;
  if (const auto* section = root["case"].as_table())
    if (const auto* value = section->get("dimension"); value != nullptr && value->is_integer())
      dimension = *value->value<long long>();
  if (dimension == 3) return read_case<3>(root, file);
  return read_case<2>(root, file);
}

}  // namespace mps
