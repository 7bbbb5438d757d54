#pragma once
/// The MPS weight function as a value type: each operator holds its own radius (MPS needs three at once).
#include <cmath>

#include "mps/core/types.hpp"

namespace mps {

/// Koshizuka & Oka (1996): w(r) = r_e / r - 1 for 0 < r < r_e, and 0 beyond.
struct Weight {
  Real radius = 0;  ///< r_e [m]

  explicit Weight(Real r_e = 0) : radius(r_e), radius2_(r_e * r_e) {}

  /// The one distance test of every neighbour pass: true when 0 < |r_ij|^2 < r_e^2.
  bool within(Real r2) const { return r2 < radius2_ && r2 > 0; }
  /// `within` as 0 or 1, without a branch (for the loops that filter a row by adding it up:
  /// docs/performance.md).
  int within_count(Real r2) const { return static_cast<int>(r2 < radius2_) & static_cast<int>(r2 > 0); }
  /// w at distance r (only meaningful where `within` holds).
  Real operator()(Real r) const { return radius / r - 1; }

 private:
  Real radius2_ = 0;
};

}  // namespace mps
