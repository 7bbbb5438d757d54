// Micro-benchmarks of the hot stages at 10^3 to 10^5 particles: neighbour search, operators, PPE assembly,
// PPE solve. The state is a tank of still water after a few real steps (so the PPE has a realistic source and
// surface).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "mps/cases/geometry.hpp"
#include "mps/operators/reference_values.hpp"
#include "mps/pressure/conjugate_gradient.hpp"
#include "mps/pressure/free_surface.hpp"
#include "mps/pressure/linear_solver.hpp"
#include "mps/pressure/pressure_system.hpp"
#include "mps/pressure/source_term.hpp"
#include "mps/time/semi_implicit_step.hpp"

namespace mps {
namespace {

constexpr Real l0 = 0.01;

/// A square tank of about `particles` particles (fluid, walls, dummies) after five steps, with its PPE
/// assembled.
struct Tank {
  ParticleSet<2> p;
  StepSettings<2> settings;
  std::unique_ptr<SemiImplicitStep<2>> step;
  PressureSystem system;
  std::vector<Real> source;

  explicit Tank(Index particles) {
    const int n = static_cast<int>(std::sqrt(static_cast<double>(particles)) * 0.93);
    Geometry<2> g;
    g.walls.push_back(box_wall({0, 0}, {n * l0, 1.2 * n * l0}, true, 1, 2));
    g.fluid.push_back({{0, 0}, {n * l0, n * l0}});
    p = build_particles(g, l0);
    settings.dt = 5e-4;
    settings.spacing = l0;
    settings.gravity = Vec<2>(0, -9.81);
    // the set-up of the timings in docs/performance.md: O-PND, number-density surface, no collisions
    settings.source = SourceSettings{DensityTerm::original, false, 0.01, 2.0};
    settings.gradient.method = GradientMethod::zeroth_order;
    settings.free_surface.method = FreeSurfaceMethod::number_density;
    settings.collision.enabled = false;
    step = std::make_unique<SemiImplicitStep<2>>(settings);
    step->initialize(p);
    StageTimer timer;
    for (int k = 0; k < 5; ++k) step->advance(p, StepForcing{}, timer);
    assemble();
  }

  Stencil<2> stencil(Real r) const {
    return {std::span<const Vec<2>>(p.position.data(), p.n_active()), step->neighbors().list(r * l0),
            Weight(r * l0)};
  }

  void assemble() {
    const auto& ref = step->references();
    const auto term = make_source_term(settings.source, settings.density, settings.dt, l0);
    source.resize(p.n_active());
    for (Index i = 0; i < p.n_active(); ++i)
      source[i] = term.at(p.number_density[i], ref.number_density.n0, 0);
    const PressureEquation eq{4.0 / (ref.laplacian.lambda * ref.laplacian.n0),
                              settings.alpha * settings.density / (settings.dt * settings.dt)};
    assemble_pressure_system<2>(
        p.n_active(), stencil(4.0), eq, source, p.pressure,
        [&](Index i) { return carries_pressure(p.kind[i]) && !p.free_surface[i]; },
        [&](Index j) { return carries_pressure(p.kind[j]); }, system);
    assign_aggregates<2>(stencil(4.0).x, SolverSettings{}.coarse_cell * l0, 4.0 * l0,
                         system);  // the default aggregates
  }
};

Tank& tank(Index particles) {
  static std::map<Index, std::unique_ptr<Tank>> tanks;
  auto& t = tanks[particles];
  if (!t) t = std::make_unique<Tank>(particles);
  return *t;
}

void set_counters(benchmark::State& state, const Tank& t) {
  state.counters["particles"] = static_cast<double>(t.p.n_active());
  // seconds per particle and call
  state.counters["per_particle"] =
      benchmark::Counter(static_cast<double>(t.p.n_active()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void neighbor_search(benchmark::State& state) {
  auto& t = tank(state.range(0));
  NeighborSearch<2> search({2.1 * l0, 4.0 * l0}, {0.4 * l0});
  auto p = t.p;  // renumbered in cell order by each build, as in a run
  for (auto _ : state) search.update(p, true, true);
  set_counters(state, t);
}

void number_density(benchmark::State& state) {
  auto& t = tank(state.range(0));
  const auto s = t.stencil(2.1);
  std::vector<Real> n(t.p.n_active());
  for (auto _ : state) {
    parallel_for(t.p.n_active(), [&](Index i) { n[i] = number_density_at(i, s); });
    benchmark::DoNotOptimize(n.data());
  }
  set_counters(state, t);
}

void viscosity_laplacian(benchmark::State& state) {
  auto& t = tank(state.range(0));
  const auto s = t.stencil(4.0);
  std::vector<Vec<2>> lap(t.p.n_active());
  const std::span<const Vec<2>> u(t.p.velocity.data(), t.p.n_active());
  for (auto _ : state) {
    parallel_for(t.p.n_active(), [&](Index i) { lap[i] = laplacian_sum_at(i, s, u); });
    benchmark::DoNotOptimize(lap.data());
  }
  set_counters(state, t);
}

void pressure_gradient(benchmark::State& state) {
  auto& t = tank(state.range(0));
  const auto s = t.stencil(2.1);
  const Real n0 = t.step->references().gradient.n0;
  GradientSettings g;
  g.method = state.range(1) ? GradientMethod::corrected : GradientMethod::zeroth_order;
  std::vector<Vec<2>> grad(t.p.n_active());
  const auto* kind = t.p.kind.data();
  for (auto _ : state) {
    parallel_for(t.p.n_active(), [&](Index i) {
      grad[i] = pressure_gradient_at(i, s, std::span<const Real>(t.p.pressure), n0, g, [kind](Index j) {
                  return carries_pressure(kind[j]);
                }).gradient;
    });
    benchmark::DoNotOptimize(grad.data());
  }
  set_counters(state, t);
}

void ppe_assembly(benchmark::State& state) {
  auto& t = tank(state.range(0));
  for (auto _ : state) t.assemble();
  set_counters(state, t);
  state.counters["stored_per_row"] =
      static_cast<double>(t.system.matrix.n_stored()) / std::max<Index>(1, t.system.n_unknowns());
  state.counters["nonzeros_per_row"] =
      static_cast<double>(t.system.matrix.n_nonzeros()) / std::max<Index>(1, t.system.n_unknowns());
}

void ppe_solve(benchmark::State& state) {
  auto& t = tank(state.range(0));
  SolverSettings settings;
  settings.method = static_cast<SolverMethod>(state.range(1));
  auto solver = make_linear_solver(settings);
  Index iterations = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(t.system.n_unknowns());  // cold start: the hardest case
    iterations = solver->solve(t.system.matrix, t.system.rhs, x, t.system.coarse()).iterations;
    benchmark::DoNotOptimize(x.data());
  }
  set_counters(state, t);
  state.counters["iterations"] = static_cast<double>(iterations);
  state.SetLabel(std::string(solver->name()));
}

/// The product q += A p of one CG iteration alone, with the bytes it must read and write (matrix: 12 bytes
/// per stored entry, plus row starts, p and q) as a rate, to set against memory_bandwidth.
void ppe_product(benchmark::State& state) {
  auto& t = tank(state.range(0));
  const CsrMatrix& a = t.system.matrix;
  std::vector<Real> p(a.n, 1.0), q(a.n, 0.0), partial;
  for (auto _ : state) {
    benchmark::DoNotOptimize(symmetric_product(a, p.data(), q.data(), partial));
    benchmark::ClobberMemory();
  }
  const double bytes = 12.0 * a.n_stored() + (4.0 + 8.0 + 16.0) * a.n;
  state.SetBytesProcessed(static_cast<int64_t>(bytes * static_cast<double>(state.iterations())));
  state.counters["stored_per_row"] = static_cast<double>(a.n_stored()) / std::max<Index>(1, a.n);
  set_counters(state, t);
}

/// Memory bandwidth of the machine as the solver sees it: a = b + s c over three arrays of `range(0)` kB in
/// all, 32 bytes moved per element (two reads, one write and its write-allocate read), in parallel.
void memory_bandwidth(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * 1024 / 24;
  std::vector<Real> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : state) {
    parallel_for(static_cast<Index>(n), [&](Index i) { a[i] = b[i] + 0.5 * c[i]; });
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(
      static_cast<int64_t>(32.0 * static_cast<double>(n) * static_cast<double>(state.iterations())));
}

BENCHMARK(neighbor_search)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(number_density)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(viscosity_laplacian)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(pressure_gradient)->ArgsProduct({{1000, 10000, 100000}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(ppe_assembly)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(ppe_solve)
    ->ArgsProduct({{1000, 10000, 100000},
                   {static_cast<long>(SolverMethod::cg_two_level), static_cast<long>(SolverMethod::cg_jacobi),
                    static_cast<long>(SolverMethod::eigen_cg_jacobi)}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(ppe_product)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(memory_bandwidth)
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->Arg(64000)
    ->Arg(256000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mps

BENCHMARK_MAIN();
