#pragma once
/// Neighbour lists of several nested radii in one compressed array (CSR: offsets and indices).
#include <span>
#include <vector>

#include "mps/core/types.hpp"

namespace mps {

/// For each particle i, the particles j != i found within the largest search radius when the list was built.
/// The radii are nested: a row holds first the neighbours within the smallest radius, then those within the
/// next one but not the smaller, and so on, each segment in increasing index order; `level_end[k][i]` is
/// where row i's neighbours within radius k end. One array thus serves every radius (the 2.1 l0 list is the
/// start of the 4 l0 one). Operators apply their own distance test to the current positions (see
/// `Weight::within`), so a list built with a skin stays valid while particles move less than half the skin.
struct NeighborList {
  std::vector<Real> radius;   ///< search radii, increasing (kernel radius plus skin) [m]
  std::vector<Index> offset;  ///< row i is index[offset[i] .. offset[i + 1])
  std::vector<Index> index;
  std::vector<std::vector<Index>>
      level_end;  ///< for all radii but the largest: end of the neighbours within it

  /// The neighbours of i within radius number `level`.
  std::span<const Index> of(Index i, int level) const {
    const Index end = level + 1 == static_cast<int>(radius.size()) ? offset[i + 1] : level_end[level][i];
    return {index.data() + offset[i], static_cast<std::size_t>(end - offset[i])};
  }
};

/// The list of one radius of a NeighborList: what the operators use.
class NeighborView {
 public:
  NeighborView(const NeighborList& list, int level) : list_(&list), level_(level) {}
  std::span<const Index> of(Index i) const { return list_->of(i, level_); }

 private:
  const NeighborList* list_;
  int level_;
};

}  // namespace mps
