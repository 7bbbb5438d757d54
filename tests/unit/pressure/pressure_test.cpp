// Pressure system, source terms and free surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "../lattice.hpp"
#include "mps/core/parallel.hpp"
#include "mps/operators/reference_values.hpp"
#include "mps/pressure/coarse_ordering.hpp"
#include "mps/pressure/conjugate_gradient.hpp"
#include "mps/pressure/free_surface.hpp"
#include "mps/pressure/linear_solver.hpp"
#include "mps/pressure/pressure_system.hpp"
#include "mps/pressure/source_term.hpp"

namespace mps {
namespace {

constexpr Real l0 = 0.01;

/// A perturbed block of water with a free surface on every side, its number density and surface flags.
struct Block {
  ParticleSet<2> p;
  NeighborSearch<2> search{{2.1 * l0, 4.0 * l0}, {}};
  PressureSystem sys;
  std::vector<Real> source;

  explicit Block(Real jitter, int n = 20) : p(test::lattice<2>(n, l0, jitter, 17)) {
    // a wall row and a dummy row under the block
    for (int k = -2; k < n + 2; ++k) {
      p.add({(k + 0.5) * l0, -0.5 * l0}, ParticleKind::wall);
      p.add({(k + 0.5) * l0, -1.5 * l0}, ParticleKind::dummy);
    }
    search.update(p, true, true);
    const Stencil<2> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
    const Real n0 = lattice_reference<2>(2.1 * l0, l0).n0;
    for (Index i = 0; i < p.size(); ++i) p.number_density[i] = number_density_at(i, s);
    FreeSurfaceSettings number_density_test;
    number_density_test.method = FreeSurfaceMethod::number_density;
    detect_free_surface<2>(p.size(), p.kind, s, p.number_density, n0, l0, number_density_test,
                           p.free_surface);
    const auto term =
        make_source_term(SourceSettings{DensityTerm::original, false, 0.01, 2.0}, 1000, 1e-3, l0);
    source.resize(p.size());
    for (Index i = 0; i < p.size(); ++i) source[i] = term.at(p.number_density[i], n0, 0);
    const auto lap_ref = lattice_reference<2>(4.0 * l0, l0);
    const PressureEquation eq{4.0 / (lap_ref.lambda * lap_ref.n0), 1e-8 * 1000 / 1e-6};
    const Stencil<2> lap{p.position, search.list(4.0 * l0), Weight(4.0 * l0)};
    std::vector<Real> guess(p.size(), 0.0);
    assemble_pressure_system<2>(
        p.size(), lap, eq, source, guess,
        [&](Index i) { return carries_pressure(p.kind[i]) && !p.free_surface[i]; },
        [&](Index j) { return carries_pressure(p.kind[j]); }, sys);
  }
};

TEST(PressureSystem, GivenSurfacePressuresEnterTheRightHandSideAsTheirCouplings) {
  // a constant field P = 100 Pa: A 1 = alpha rho / dt^2 + the couplings to the Dirichlet neighbours, so the
  // right-hand side must grow by 100 (A 1 - alpha rho / dt^2) row by row, and the matrix stay the same
  Block b(0.05);
  const auto lap_ref = lattice_reference<2>(4.0 * l0, l0);
  const PressureEquation eq{4.0 / (lap_ref.lambda * lap_ref.n0), 1e-8 * 1000 / 1e-6};
  const Stencil<2> lap{b.p.position, b.search.list(4.0 * l0), Weight(4.0 * l0)};
  const std::vector<Real> guess(b.p.size(), 0.0), given(b.p.size(), 100.0);
  PressureSystem with;
  assemble_pressure_system<2>(
      b.p.size(), lap, eq, b.source, guess,
      [&](Index i) { return carries_pressure(b.p.kind[i]) && !b.p.free_surface[i]; },
      [&](Index j) { return carries_pressure(b.p.kind[j]); }, with, given);
  ASSERT_EQ(with.n_unknowns(), b.sys.n_unknowns());
  EXPECT_EQ(with.matrix.value, b.sys.matrix.value);
  const Eigen::VectorXd row_sums = b.sys.matrix.full() * Eigen::VectorXd::Ones(b.sys.n_unknowns());
  Index coupled = 0;
  for (Index r = 0; r < with.n_unknowns(); ++r) {
    const Real expected = 100.0 * (row_sums[r] - eq.compressibility);
    EXPECT_NEAR(with.rhs[r] - b.sys.rhs[r], expected,
                1e-9 * std::abs(b.sys.matrix.value[b.sys.matrix.row_start[r]]) * 100);
    coupled += expected > 1e-6 ? 1 : 0;
  }
  EXPECT_GT(coupled, 50);  // the rows next to the surface
}

TEST(PressureSystem, UpperTriangleMatchesBruteForceAndIsPositiveDefinite) {
  Block b(0.15);
  ASSERT_GT(b.sys.n_unknowns(), 100);
  const CsrMatrix& m = b.sys.matrix;
  for (Index r = 0; r < m.n; ++r) {
    // the diagonal first and once, then columns above it, each once
    const auto first = m.column.begin() + m.row_start[r], last = m.column.begin() + m.row_start[r + 1];
    EXPECT_EQ(*first, r);
    std::vector<Index> columns(first + 1, last);
    std::sort(columns.begin(), columns.end());
    EXPECT_TRUE(std::adjacent_find(columns.begin(), columns.end()) == columns.end());
    if (!columns.empty()) {
      EXPECT_GT(columns.front(), r);
      EXPECT_LE(columns.back() - r, m.bandwidth);
    }
  }
  // every entry against the pairs found by brute force: a_ij = -c w(r_ij) between unknowns; the diagonal
  // sums c w over all pressure-carrying neighbours plus the compressibility term
  const Real re = 4.0 * l0, c = 4.0 / (lattice_reference<2>(re, l0).lambda * lattice_reference<2>(re, l0).n0);
  const Real compressibility = 1e-8 * 1000 / 1e-6;
  const Eigen::SparseMatrix<Real> column_major = m.full();
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(m.n, m.n);
  for (Index i = 0; i < b.p.size(); ++i) {
    const Index ri = b.sys.row_of[i];
    if (ri < 0) continue;
    expected(ri, ri) += compressibility;
    for (Index j = 0; j < b.p.size(); ++j) {
      const Real d = (b.p.position[j] - b.p.position[i]).norm();
      if (j == i || !carries_pressure(b.p.kind[j]) || d >= re) continue;
      const Real w = c * (re / d - 1);
      expected(ri, ri) += w;
      if (b.sys.row_of[j] >= 0) expected(ri, b.sys.row_of[j]) = -w;
    }
  }
  EXPECT_LT((Eigen::MatrixXd(column_major) - expected).norm(), 1e-12 * expected.norm());
  const SparseMatrix a = column_major;
  for (Index r = 0; r < a.rows(); ++r) {
    Real off = 0, diag = 0;
    for (SparseMatrix::InnerIterator it(a, r); it; ++it) (it.col() == r ? diag : off) += std::abs(it.value());
    EXPECT_GT(diag, 0);
    EXPECT_GE(diag,
              off);  // weakly diagonally dominant: the Dirichlet and dummy-free rows make it strict somewhere
  }
  // positive definite: a Cholesky factorisation exists
  Eigen::SimplicialLLT<Eigen::SparseMatrix<Real>> llt(column_major);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(PressureSystem, DummiesAndSurfaceParticlesCarryNoUnknown) {
  Block b(0.1);
  for (Index i = 0; i < b.p.size(); ++i) {
    const bool expected = carries_pressure(b.p.kind[i]) && !b.p.free_surface[i];
    EXPECT_EQ(b.sys.row_of[i] >= 0, expected);
  }
}

TEST(LinearSolver, ConjugateGradientMeetsTheRelativeTolerance) {
  Block b(0.15);
  SolverSettings settings;
  settings.tolerance = 1e-10;
  auto solver = make_linear_solver(settings);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.sys.n_unknowns());
  const SolveStats stats = solver->solve(b.sys.matrix, b.sys.rhs, x);
  EXPECT_TRUE(stats.converged);
  const Eigen::VectorXd r = b.sys.rhs - b.sys.matrix.full() * x;
  EXPECT_LT(r.norm(), 2e-10 * b.sys.rhs.norm());
  // warm start from the solution: nothing left to do
  const SolveStats again = solver->solve(b.sys.matrix, b.sys.rhs, x);
  EXPECT_LE(again.iterations, 1);
}

/// Condition number of the SPD matrix a (power iterations on A and on A^-1 through its factorisation).
template <class Llt>
Real condition_number(const SparseMatrix& a, const Llt& llt) {
  Eigen::VectorXd v = Eigen::VectorXd::Ones(a.rows()), w = v;
  Real largest = 0, smallest_inverse = 0;
  for (int k = 0; k < 300; ++k) {
    v = a * v.normalized();
    largest = v.norm();
    w = llt.solve(w.normalized());
    smallest_inverse = w.norm();
  }
  return largest * smallest_inverse;
}

TEST(LinearSolver, EverySolverGivesTheReferencePressureWithinItsTolerance) {
  Block b(0.15, 40);
  const Eigen::SparseMatrix<Real> column_major = b.sys.matrix.full();
  const SparseMatrix a = column_major;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<Real>> llt(column_major);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Eigen::VectorXd reference = llt.solve(b.sys.rhs);
  // |x - x_ref| / |x_ref| <= kappa |r| / |b|: the bound a solver meeting the tolerance must satisfy
  const Real tolerance = 1e-8, kappa = condition_number(a, llt);
  ASSERT_LT(kappa * tolerance, 1e-4);  // the check below is a sharp one
  for (SolverMethod method :
       {SolverMethod::cg_two_level, SolverMethod::cg_jacobi, SolverMethod::eigen_cg_jacobi})
    for (Real cell : {2.0, 4.0, 8.0}) {
      if (method != SolverMethod::cg_two_level && cell != 4.0) continue;
      SolverSettings settings;
      settings.method = method;
      settings.tolerance = tolerance;
      assign_aggregates<2>(b.p.position, cell * l0, 4.0 * l0, b.sys);
      auto solver = make_linear_solver(settings);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(b.sys.n_unknowns());
      const SolveStats stats = solver->solve(b.sys.matrix, b.sys.rhs, x, b.sys.coarse());
      SCOPED_TRACE(std::string(to_string(method)) + " coarse cell " + std::to_string(cell));
      EXPECT_TRUE(stats.converged);
      const Real residual = (b.sys.rhs - a * x).norm() / b.sys.rhs.norm();
      EXPECT_LE(residual, 1.01 * tolerance);
      EXPECT_LE((x - reference).norm() / reference.norm(), kappa * residual);
    }
}

/// Checks a dissection of `cells` with separators `width` layers thick: a permutation, halves that never
/// come within `width` layers of each other, halves of nearly equal size and a separator of one cut.
template <int Dim>
void expect_valid_dissection(const std::vector<std::array<long long, Dim>>& cells, long long width,
                             Index separator_cells) {
  const Dissection d = nested_dissection<Dim>(cells, width);
  ASSERT_EQ(d.order.size(), cells.size());
  std::vector<Index> sorted = d.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], static_cast<Index>(k));
  EXPECT_EQ(d.first + d.second + d.separator, static_cast<Index>(cells.size()));
  EXPECT_LE(std::abs(d.first - d.second), d.separator + 1);
  EXPECT_EQ(d.separator, separator_cells);
  for (Index a = 0; a < d.first; ++a)
    for (Index b = d.first; b < d.first + d.second; ++b) {
      const auto &u = cells[d.order[a]], &v = cells[d.order[b]];
      bool apart = false;
      for (int k = 0; k < Dim; ++k) apart = apart || std::abs(u[k] - v[k]) > width;
      ASSERT_TRUE(apart) << "cells " << d.order[a] << " and " << d.order[b] << " couple";
    }
}

TEST(CoarseOrdering, AggregatesAreTheOccupiedCellsOnDenseAndSparseGrids) {
  // a block of points, then the same block with a far copy (a coarse grid too sparse for a dense index)
  std::mt19937 rng(3);
  std::uniform_real_distribution<Real> u(0.0, 0.2);
  for (Real far : {0.0, 1000.0}) {
    std::vector<Vec<2>> x;
    for (int k = 0; k < 400; ++k) x.push_back({u(rng) + (k % 2 ? far : 0.0), u(rng)});
    PressureSystem sys;
    sys.matrix.n = static_cast<Index>(x.size());
    for (Index r = 0; r < sys.matrix.n; ++r) sys.particle_of.push_back(r);
    const Real cell = 0.04;
    assign_aggregates<2>(x, cell, cell, sys);
    std::map<std::pair<long long, long long>, Index> of_cell;
    for (Index r = 0; r < sys.matrix.n; ++r) {
      const std::pair<long long, long long> c{static_cast<long long>(std::floor(x[r][0] / cell)),
                                              static_cast<long long>(std::floor(x[r][1] / cell))};
      const Index a = sys.aggregate_of_row[r];
      ASSERT_GE(a, 0);
      ASSERT_LT(a, sys.n_aggregates);
      const auto [at, inserted] = of_cell.emplace(c, a);
      EXPECT_EQ(at->second, a) << "rows of one cell in two aggregates";
    }
    EXPECT_EQ(static_cast<Index>(of_cell.size()), sys.n_aggregates) << "one aggregate per occupied cell";
    std::set<Index> distinct;
    for (const auto& entry : of_cell) distinct.insert(entry.second);
    EXPECT_EQ(distinct.size(), of_cell.size()) << "two cells in one aggregate";
    const auto parts = sys.coarse().parts;
    EXPECT_EQ(parts[0] + parts[1] + parts[2], sys.n_aggregates);
  }
}

TEST(CoarseOrdering, ASystemThatKeepsItsNumberingGetsWhatAFreshOneGets) {
  // one system through a sequence of point sets (the same cells again, other cells, the same cells shifted
  // by a whole cell, a smaller set) against a fresh system for each: the kept numbering must never serve
  // cells it was not made for
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> u(0.0, 0.2);
  const Real cell = 0.04;
  std::vector<Vec<2>> base;
  for (int k = 0; k < 600; ++k) base.push_back({u(rng), u(rng)});
  const auto moved = [&](Real dx, Real dy, std::size_t count) {
    std::vector<Vec<2>> x(base.begin(), base.begin() + static_cast<std::ptrdiff_t>(count));
    for (auto& p : x) p += Vec<2>(dx, dy);
    return x;
  };
  const std::vector<std::vector<Vec<2>>> sets{moved(0, 0, 600),    moved(0.02, 0, 600), moved(0, 0, 600),
                                              moved(cell, 0, 600), moved(0, 0, 12),     moved(0, 0, 600)};
  PressureSystem kept;
  std::set<std::uint64_t> signatures;
  for (const auto& x : sets) {
    PressureSystem fresh;
    for (PressureSystem* sys : {&kept, &fresh}) {
      sys->matrix.n = static_cast<Index>(x.size());
      sys->particle_of.resize(x.size());
      for (Index r = 0; r < sys->matrix.n; ++r) sys->particle_of[r] = r;
      assign_aggregates<2>(x, cell, 2 * cell, *sys);
    }
    EXPECT_EQ(kept.aggregate_of_row, fresh.aggregate_of_row);
    EXPECT_EQ(kept.n_aggregates, fresh.n_aggregates);
    EXPECT_EQ(kept.aggregate_signature, fresh.aggregate_signature);
    EXPECT_EQ(kept.aggregate_parts, fresh.aggregate_parts);
    signatures.insert(fresh.aggregate_signature);
  }
  // four different sets of cells (the one shifted by a cell has the same cells relative to its corner)
  EXPECT_EQ(signatures.size(), 4u);
}

TEST(CoarseOrdering, NestedDissectionSeparatesTheHalvesIn2DAnd3D) {
  // a long shallow tank of 60 x 12 cells with a step in its floor, cut across its length
  std::vector<std::array<long long, 2>> tank;
  for (long long y = 0; y < 12; ++y)
    for (long long x = 0; x < 60; ++x)
      if (!(x > 40 && y < 3)) tank.push_back({x, y});
  expect_valid_dissection<2>(tank, 1, 12);
  expect_valid_dissection<2>(tank, 2, 24);
  std::vector<std::array<long long, 3>> box;
  for (long long z = 0; z < 6; ++z)
    for (long long y = 0; y < 14; ++y)
      for (long long x = 0; x < 8; ++x) box.push_back({x, y, z});
  expect_valid_dissection<3>(box, 1, 8 * 6);
  // too few cells to cut: all first half
  const Dissection small = nested_dissection<2>(std::vector<std::array<long long, 2>>{{0, 0}, {1, 0}}, 1);
  EXPECT_EQ(small.first, 2);
  EXPECT_EQ(small.second + small.separator, 0);
}

TEST(LinearSolver, TwoLevelSolveSplitsTheCoarseSolveAndGivesTheSameBitsOnOneAndTwoThreads) {
  Block b(0.15, 60);
  assign_aggregates<2>(b.p.position, 2.0 * l0, 4.0 * l0, b.sys);
  const auto parts = b.sys.coarse().parts;
  ASSERT_GT(parts[1], 0);
  SolverSettings settings;
  settings.tolerance = 1e-10;
  const int threads = thread_count();
  std::vector<Eigen::VectorXd> x;
  for (int t : {1, 2}) {
    set_thread_count(t);
    ConjugateGradient solver(settings, true);
    x.push_back(Eigen::VectorXd::Zero(b.sys.n_unknowns()));
    const SolveStats stats = solver.solve(b.sys.matrix, b.sys.rhs, x.back(), b.sys.coarse());
    EXPECT_TRUE(stats.converged);
    EXPECT_TRUE(solver.coarse_solve_split());
    EXPECT_LE((b.sys.rhs - b.sys.matrix.full() * x.back()).norm(), 1.01e-10 * b.sys.rhs.norm());
    EXPECT_LT(stats.iterations, 40);  // the coarse correction works: Jacobi alone needs over 100
  }
  set_thread_count(threads);
  EXPECT_EQ((x[0] - x[1]).cwiseAbs().maxCoeff(), 0.0);
  // the split coarse solve against a direct solve of E = Z^T A Z built here
  const Index m = b.sys.n_aggregates, n = b.sys.n_unknowns();
  Eigen::SparseMatrix<Real> z(n, m);
  std::vector<Eigen::Triplet<Real>> ones;
  for (Index r = 0; r < n; ++r) ones.emplace_back(r, b.sys.aggregate_of_row[r], 1.0);
  z.setFromTriplets(ones.begin(), ones.end());
  const Eigen::SparseMatrix<Real> e = Eigen::SparseMatrix<Real>(z.transpose()) * b.sys.matrix.full() * z;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<Real>> direct(e);
  ASSERT_EQ(direct.info(), Eigen::Success);
  const Eigen::VectorXd r = b.sys.rhs - b.sys.matrix.full() * Eigen::VectorXd::Constant(n, 1.0);
  const Eigen::VectorXd reference = direct.solve(Eigen::VectorXd(z.transpose() * r));
  for (int t : {1, 2}) {
    set_thread_count(t);
    ConjugateGradient solver(settings, true);
    const Eigen::VectorXd ec = solver.coarse_correction(b.sys.matrix, b.sys.coarse(), r);
    EXPECT_TRUE(solver.coarse_solve_split());
    ASSERT_EQ(ec.size(), m);
    EXPECT_LT((ec - reference).norm(), 1e-10 * reference.norm()) << t << " thread(s)";
  }
  set_thread_count(threads);
}

TEST(SourceTerm, ProposedEqualsOriginalWithGammaFromTheCourantNumber) {
  const Real rho = 998, dt = 2e-4, c_s = 2, n0 = 6.54;
  for (bool df : {false, true}) {
    SourceSettings proposed{DensityTerm::proposed, df, 0.01, c_s};
    const Real courant = c_s * dt / l0;
    SourceSettings original{DensityTerm::original, df, courant * courant, c_s};
    const auto p = make_source_term(proposed, rho, dt, l0), o = make_source_term(original, rho, dt, l0);
    EXPECT_NEAR(p.density, o.density, 1e-12 * o.density);
    // the divergence term: rho / delta_t against rho / dt, i.e. scaled by C_r exactly as the paper's Eq. 7
    if (df) {
      EXPECT_NEAR(p.divergence, courant * o.divergence, 1e-12 * o.divergence);
    }
    for (Real n : {6.3, 6.54, 6.8}) EXPECT_NEAR(p.at(n, n0, 0), o.at(n, n0, 0), 1e-12 * std::abs(o.density));
  }
  const auto o = make_source_term(SourceSettings{DensityTerm::original, true, 0.01, c_s}, rho, dt, l0);
  EXPECT_NEAR(o.density, 0.01 * rho / (dt * dt), 1e-9);
  EXPECT_NEAR(o.divergence, rho / dt, 1e-9);
  EXPECT_TRUE(o.uses_start_density);
}

TEST(FreeSurface, NumberDensityTestMarksTheOuterRow) {
  Block b(0);
  const int n = 20;
  for (Index i = 0; i < b.p.size(); ++i) {
    if (b.p.kind[i] != ParticleKind::fluid) continue;
    const Vec<2> x = b.p.position[i];
    const bool outer = x[0] < l0 || x[0] > (n - 1) * l0 || x[1] > (n - 1) * l0;
    const bool deep = x[0] > 3 * l0 && x[0] < (n - 3) * l0 && x[1] < (n - 3) * l0;
    if (outer) {
      EXPECT_TRUE(b.p.free_surface[i]) << x.transpose();
    }
    if (deep) {
      EXPECT_FALSE(b.p.free_surface[i]) << x.transpose();
    }
  }
}

}  // namespace
}  // namespace mps

namespace mps {
namespace {

/// A solver loaded from a checkpoint goes on with the coarse factorisation the saved one kept (that of an
/// earlier matrix), to the same bits; a fresh solver, which factorises the new matrix, does not.
TEST(LinearSolver, TwoLevelStateFromACheckpointGivesTheSameBitsAsTheSolverThatSavedIt) {
  Block b(0.15, 40);
  assign_aggregates<2>(b.p.position, 2.0 * l0, 4.0 * l0, b.sys);
  SolverSettings settings;
  ConjugateGradient saved(settings, true);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.sys.n_unknowns());
  ASSERT_TRUE(saved.solve(b.sys.matrix, b.sys.rhs, x, b.sys.coarse()).coarse_factorised);
  StateWriter w;
  saved.save_state(w);
  ConjugateGradient loaded(settings, true);
  StateReader r(w.bytes());
  loaded.load_state(r);
  EXPECT_TRUE(r.done());
  // the next step's matrix: the same aggregates, other values
  CsrMatrix next = b.sys.matrix;
  for (std::size_t k = 0; k < next.value.size(); ++k) next.value[k] *= 1.0 + 0.05 * std::sin(0.7 * k);
  std::vector<Eigen::VectorXd> solutions;
  std::vector<SolveStats> stats;
  ConjugateGradient fresh(settings, true);
  for (LinearSolver* s : std::initializer_list<LinearSolver*>{&saved, &loaded, &fresh}) {
    solutions.push_back(Eigen::VectorXd::Zero(next.n));
    stats.push_back(s->solve(next, b.sys.rhs, solutions.back(), b.sys.coarse()));
  }
  EXPECT_FALSE(stats[0].coarse_factorised);  // kept from the first solve
  EXPECT_FALSE(stats[1].coarse_factorised);
  EXPECT_EQ(stats[0].iterations, stats[1].iterations);
  EXPECT_EQ((solutions[0] - solutions[1]).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(stats[2].coarse_factorised);
  EXPECT_GT((solutions[0] - solutions[2]).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace mps
