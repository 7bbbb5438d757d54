// Neighbour search against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "../lattice.hpp"
#include "mps/neighbors/neighbor_search.hpp"

namespace mps {
namespace {

template <int Dim>
ParticleSet<Dim> random_particles(int n, Real size, unsigned seed) {
  ParticleSet<Dim> p;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u(0, size);
  for (int i = 0; i < n; ++i) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = u(rng);
    p.add(x, i % 7 == 0 ? ParticleKind::dummy : ParticleKind::fluid);
  }
  return p;
}

/// Pairs (by id) within radius r, brute force.
template <int Dim>
std::set<std::pair<std::uint32_t, std::uint32_t>> brute_pairs(const ParticleSet<Dim>& p, Real r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (Index i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::dummy) continue;
    for (Index j = 0; j < p.size(); ++j)
      if (j != i && (p.position[j] - p.position[i]).squaredNorm() < r * r) pairs.insert({p.id[i], p.id[j]});
  }
  return pairs;
}

template <int Dim>
std::set<std::pair<std::uint32_t, std::uint32_t>> listed_pairs(const ParticleSet<Dim>& p, NeighborView l,
                                                               Real r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (Index i = 0; i < p.size(); ++i) {
    const auto row = l.of(i);
    // each neighbour once
    std::vector<Index> sorted(row.begin(), row.end());
    std::sort(sorted.begin(), sorted.end());
    EXPECT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
    for (Index j : row)
      if ((p.position[j] - p.position[i]).squaredNorm() < r * r) pairs.insert({p.id[i], p.id[j]});
  }
  return pairs;
}

/// The documented order of a nested row: the neighbours within the small radius, then the others, each
/// segment in increasing index order (whether the particles were renumbered or the segments sorted).
template <int Dim>
void expect_sorted_segments(const NeighborSearch<Dim>& search, Real small, Real large, Index n) {
  for (Index i = 0; i < n; ++i) {
    const auto inner = search.list(small).of(i), all = search.list(large).of(i);
    ASSERT_LE(inner.size(), all.size());
    EXPECT_TRUE(std::equal(inner.begin(), inner.end(), all.begin())) << i;
    EXPECT_TRUE(std::is_sorted(inner.begin(), inner.end())) << i;
    EXPECT_TRUE(std::is_sorted(all.begin() + static_cast<std::ptrdiff_t>(inner.size()), all.end())) << i;
  }
}

template <int Dim>
void check_against_brute_force(bool reorder, Real skin) {
  auto p = random_particles<Dim>(Dim == 2 ? 3000 : 4000, 1.0, 5);
  const Real small = Dim == 2 ? 0.021 : 0.06, large = Dim == 2 ? 0.04 : 0.11;
  NeighborSearch<Dim> search({small, large}, {skin});
  search.update(p, reorder, true);
  expect_sorted_segments(search, small, large, p.size());
  EXPECT_EQ(listed_pairs(p, search.list(small), small), brute_pairs(p, small));
  EXPECT_EQ(listed_pairs(p, search.list(large), large), brute_pairs(p, large));
  // dummies get no row
  for (Index i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::dummy) {
      EXPECT_EQ(search.list(large).of(i).size(), 0u);
    }
  if (skin == 0) return;
  // particles moved by less than skin / 2: the lists are still complete without a rebuild
  std::mt19937 rng(9);
  std::uniform_real_distribution<Real> u(-0.49 * skin / std::sqrt(Real(Dim)),
                                         0.49 * skin / std::sqrt(Real(Dim)));
  for (Index i = 0; i < p.size(); ++i)
    for (int d = 0; d < Dim; ++d) p.position[i][d] += u(rng);
  EXPECT_FALSE(search.update(p, reorder));
  EXPECT_EQ(listed_pairs(p, search.list(large), large), brute_pairs(p, large));
  // one particle moving further forces a rebuild
  p.position[0][0] += skin;
  EXPECT_TRUE(search.update(p, reorder));
  expect_sorted_segments(search, small, large, p.size());
  EXPECT_EQ(listed_pairs(p, search.list(small), small), brute_pairs(p, small));
}

TEST(NeighborSearch, MatchesBruteForce2D) {
  check_against_brute_force<2>(false, 0);
}
TEST(NeighborSearch, MatchesBruteForce2DReordered) {
  check_against_brute_force<2>(true, 0);
}
TEST(NeighborSearch, SkinKeepsListsValid2D) {
  check_against_brute_force<2>(true, 0.005);
}
TEST(NeighborSearch, MatchesBruteForce3D) {
  check_against_brute_force<3>(false, 0);
}
TEST(NeighborSearch, SkinKeepsListsValid3D) {
  check_against_brute_force<3>(true, 0.01);
}

TEST(NeighborSearch, ReorderingPutsParticlesInCellOrderAndKeepsIds) {
  auto p = random_particles<2>(2000, 1.0, 3);
  auto before = p;
  NeighborSearch<2> search({0.05}, {});
  search.update(p, true, true);
  std::vector<bool> seen(p.size(), false);
  for (Index i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.position[i], before.position[p.id[i]]);
    seen[p.id[i]] = true;
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](bool b) { return b; }));
  // cell order: consecutive particles are in non-decreasing cell rows
  const Real h = search.cells().cell_size();
  const auto [fast, slow] = search.cells().axis_order();
  for (Index i = 1; i < p.size(); ++i) {
    const auto a = search.cells().coord_of(p.position[i - 1]), b = search.cells().coord_of(p.position[i]);
    EXPECT_TRUE(a[slow] < b[slow] || (a[slow] == b[slow] && a[fast] <= b[fast])) << i << " " << h;
  }
}

TEST(NeighborSearch, TheLongestAxisVariesSlowest) {
  // a long, shallow strip: the cell order runs up the short columns and along the strip
  ParticleSet<2> p;
  for (int i = 0; i < 400; ++i)
    for (int k = 0; k < 10; ++k) p.add({0.01 * i, 0.01 * k}, ParticleKind::fluid);
  NeighborSearch<2> search({0.021, 0.04}, {});
  search.update(p, true, true);
  EXPECT_EQ(search.cells().axis_order()[0], 1);
  for (Index i = 1; i < p.size(); ++i) EXPECT_GE(p.position[i][0], p.position[i - 1][0] - 0.02);
  EXPECT_EQ(listed_pairs(p, search.list(0.04), 0.04), brute_pairs(p, 0.04));
}

TEST(ParticleSet, RetiredParticlesMoveBehindTheActiveOnes) {
  auto p = test::lattice<2>(4, 1.0);
  const Index left = p.retire_if([&](Index i) { return p.position[i][0] > 3.0; });
  EXPECT_EQ(left, 4);
  EXPECT_EQ(p.n_active(), 12);
  EXPECT_EQ(p.n_lost(), 4);
  for (Index i = 0; i < p.n_active(); ++i) EXPECT_LT(p.position[i][0], 3.0);
  for (Index i = p.n_active(); i < p.size(); ++i) EXPECT_GT(p.position[i][0], 3.0);
}

}  // namespace
}  // namespace mps

namespace mps {
namespace {

/// The lists rebuilt from a checkpoint are those the run had, entry for entry: after a renumbering build
/// and after a build without renumbering, with the particles moved since (within the skin).
TEST(NeighborSearch, ListsLoadedFromACheckpointAreTheListsThatWereSaved) {
  const Real small = 0.021, large = 0.04, skin = 0.004;
  for (const bool last_build_reordered : {true, false}) {
    auto p = random_particles<2>(3000, 1.0, 5);
    NeighborSearch<2> search({small, large}, {skin});
    search.update(p, true, true);
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> u(-0.01, 0.01);
    for (Index i = 0; i < p.size(); ++i) p.position[i] += Vec<2>(u(rng), u(rng));
    search.update(p, last_build_reordered, true);
    for (Index i = 0; i < p.size(); ++i) p.position[i] += Vec<2>(0.1 * u(rng), 0.1 * u(rng));  // no rebuild
    StateWriter w;
    search.save_state(w);
    NeighborSearch<2> loaded({small, large}, {skin});
    StateReader r(w.bytes());
    loaded.load_state(r, p);
    EXPECT_TRUE(r.done());
    EXPECT_EQ(loaded.n_builds(), search.n_builds());
    EXPECT_EQ(loaded.cells().axis_order(), search.cells().axis_order());
    for (const Real radius : {small, large})
      for (Index i = 0; i < p.size(); ++i) {
        const auto a = search.list(radius).of(i), b = loaded.list(radius).of(i);
        ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << i << " " << last_build_reordered;
      }
    // and both decide alike when the next rebuild is due
    p.position[7][0] += skin;
    EXPECT_TRUE(search.update(p, false));
    EXPECT_TRUE(loaded.update(p, false));
  }
}

}  // namespace
}  // namespace mps
