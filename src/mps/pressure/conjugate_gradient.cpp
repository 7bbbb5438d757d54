#include "mps/pressure/conjugate_gradient.hpp"

#include <algorithm>
#include <cmath>

#include "mps/core/parallel.hpp"

namespace mps {

namespace {

constexpr Index block = 2048;  // entries per partial sum

/// Sum of f(i) over i in [0, n), computed over fixed blocks of indices and added up in block order: the same
/// bits whatever the number of threads.
template <class F>
Real deterministic_sum(Index n, std::vector<Real>& partial, F&& f) {
  const Index blocks = (n + block - 1) / block;
  partial.assign(blocks, 0);
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < blocks; ++k) {
    Real s = 0;
    const Index end = std::min(n, (k + 1) * block);
    for (Index i = k * block; i < end; ++i) s += f(i);
    partial[k] = s;
  }
  Real total = 0;
  for (Real s : partial) total += s;
  return total;
}

}  // namespace

namespace {

/// The cut of the rows into the blocks of the symmetric product: blocks of at least the bandwidth, as many as
/// possible up to 64 and a multiple of 8 where the bandwidth allows it, so that each phase splits evenly over
/// 1, 2, 4 or 8 threads. The cut depends on the matrix only, never on the number of threads.
struct ProductBlocks {
  Index count = 1, size = 0;
  explicit ProductBlocks(const CsrMatrix& a) {
    count = std::min<Index>(64, a.n / std::max<Index>(a.bandwidth, 64));
    if (count >= 8) count -= count % 8;
    count = std::max<Index>(count, 1);
    size = (a.n + count - 1) / count;
  }
};

/// Does nothing to a range of rows.
struct NoPreparation {
  void operator()(Index, Index) const {}
};

/// The product inside a parallel region (orphaned work-sharing loops; every thread of the region must call
/// it). Writes v . A v of block b to partial[b]; q must be zero or hold terms to add to, unless `prepare`
/// writes them: prepare(first, last) is called for the rows [first, last) of every block before any product
/// term reads v or writes q there, by the thread that owns the block in the other passes (an even block
/// prepares itself and the odd block after it, the only rows its product touches in its phase).
template <class Prepare = NoPreparation>
void symmetric_product_in_region(const CsrMatrix& a, const ProductBlocks& blocks, const Real* v_in,
                                 Real* q_out, Real* partial, Prepare&& prepare = {}) {
  const Real* __restrict v = v_in;
  Real* __restrict q = q_out;
  const Index n = a.n;
  const Index* __restrict row = a.row_start.data();
  const Index* __restrict col = a.column.data();
  const Real* __restrict val = a.value.data();
  for (Index phase = 0; phase < 2; ++phase) {
#pragma omp for schedule(static)
    for (Index b = phase; b < blocks.count; b += 2) {
      if (phase == 0) {
        prepare(b * blocks.size, std::min(n, (b + 1) * blocks.size));
        if (b + 1 < blocks.count) prepare((b + 1) * blocks.size, std::min(n, (b + 2) * blocks.size));
      }
      Real s = 0;
      const Index end = std::min(n, (b + 1) * blocks.size);
      for (Index i = b * blocks.size; i < end; ++i) {
        const Real vi = v[i];
        const Index first = row[i], last = row[i + 1];
        const Real diagonal = val[first] * vi;
        Real g0 = 0, g1 = 0;
        Index k = first + 1;
        for (; k + 2 <= last; k += 2) {
          const Index c0 = col[k], c1 = col[k + 1];
          const Real u0 = val[k], u1 = val[k + 1];
          g0 += u0 * v[c0];
          g1 += u1 * v[c1];
          q[c0] += u0 * vi;
          q[c1] += u1 * vi;
        }
        for (; k < last; ++k) {
          g0 += val[k] * v[col[k]];
          q[col[k]] += val[k] * vi;
        }
        const Real g = g0 + g1;
        q[i] += diagonal + g;
        s += vi * (diagonal + 2 * g);
      }
      partial[b] = s;
    }
  }
}

Real sum_in_order(const Real* partial, Index count, Index stride = 1) {
  Real total = 0;
  for (Index k = 0; k < count; ++k) total += partial[k * stride];
  return total;
}

}  // namespace

/// q += A v for the symmetric A stored as its upper triangle (CsrMatrix); returns v . A v. A stored entry
/// u_ij (j > i) adds u_ij v_j to q_i and u_ij v_i to q_j. The rows are cut into blocks of at least the
/// bandwidth, so that a block adds to its own rows and to those of the next block only: the even blocks run
/// in parallel, then the odd ones, and every q_j receives its terms in the same order whatever the number of
/// threads. v . A v = sum_i v_i (d_i v_i + 2 sum_{j>i} u_ij v_j) is summed per block, blocks in order.
Real symmetric_product(const CsrMatrix& a, const Real* v, Real* q, std::vector<Real>& partial) {
  const ProductBlocks blocks(a);
  partial.assign(blocks.count, 0);
#pragma omp parallel
  symmetric_product_in_region(a, blocks, v, q, partial.data());
  return sum_in_order(partial.data(), blocks.count);
}

bool ConjugateGradient::setup_coarse(const CsrMatrix& a, const CoarseSpace& coarse) {
  const Index n = a.n, m = coarse.n_aggregates;
  if (!two_level_ || m < 2 || static_cast<Index>(coarse.aggregate_of_row.size()) != n) return false;
  aggregate_ = coarse.aggregate_of_row.data();
  // rows grouped by aggregate, in increasing order within an aggregate
  group_by_key(coarse.aggregate_of_row, m, aggregate_start_, aggregate_rows_);
  // the factorisation of an earlier solve serves while the aggregates are the same cells: E changes with the
  // particles' small moves only, and any symmetric positive definite E keeps the preconditioner so
  if (coarse_analysed_ && coarse.signature != 0 && coarse.signature == coarse_signature_ &&
      coarse_matrix_.rows() == m && coarse_age_ < settings_.coarse_reuse) {
    ++coarse_age_;
    return true;
  }
  coarse_signature_ = coarse.signature;
  coarse_age_ = 1;
  // E = Z^T A Z from the upper triangle: F_IJ = sum of u_ij (j > i) over i in I, j in J, plus half the
  // diagonals of I on F_II; then E = F + F^T. Each aggregate's row of F is accumulated by one thread, which
  // finds an entry through a marker array over the aggregates.
  coarse_rows_.resize(m);
#pragma omp parallel
  {
    std::vector<Index> slot(m, -1);
#pragma omp for schedule(dynamic, 16)
    for (Index big = 0; big < m; ++big) {
      auto& entries = coarse_rows_[big];
      entries.clear();
      for (Index k = aggregate_start_[big]; k < aggregate_start_[big + 1]; ++k) {
        const Index i = aggregate_rows_[k];
        for (Index e = a.row_start[i]; e < a.row_start[i + 1]; ++e) {
          const Index j = aggregate_[a.column[e]];
          if (slot[j] < 0) {
            slot[j] = static_cast<Index>(entries.size());
            entries.emplace_back(j, 0);
          }
          entries[slot[j]].second += e == a.row_start[i] ? a.value[e] / 2 : a.value[e];
        }
      }
      for (const auto& entry : entries) slot[entry.first] = -1;
      std::sort(entries.begin(), entries.end(),
                [](const auto& u, const auto& v) { return u.first < v.first; });
    }
  }
  // G = F^T: column I of G is row I of F, written straight into the compressed arrays
  Index nonzeros = 0;
  for (const auto& entries : coarse_rows_) nonzeros += static_cast<Index>(entries.size());
  Eigen::SparseMatrix<Real> g(m, m);
  g.resizeNonZeros(nonzeros);
  {
    Index at = 0;
    for (Index big = 0; big < m; ++big) {
      g.outerIndexPtr()[big] = at;
      for (const auto& [j, v] : coarse_rows_[big]) {
        g.innerIndexPtr()[at] = j;
        g.valuePtr()[at++] = v;
      }
    }
    g.outerIndexPtr()[m] = at;
  }
  Eigen::SparseMatrix<Real> e = g + Eigen::SparseMatrix<Real>(g.transpose());
  const bool same_pattern =
      coarse_matrix_.rows() == m && coarse_matrix_.nonZeros() == e.nonZeros() &&
      std::equal(e.outerIndexPtr(), e.outerIndexPtr() + m + 1, coarse_matrix_.outerIndexPtr()) &&
      std::equal(e.innerIndexPtr(), e.innerIndexPtr() + e.nonZeros(), coarse_matrix_.innerIndexPtr());
  coarse_matrix_ = std::move(e);
  // the ordering and symbolic analysis are kept while the coarse pattern does not change
  if (!same_pattern || !coarse_analysed_) {
    coarse_factor_.analyzePattern(coarse_matrix_);
    coarse_analysed_ = true;
  }
  coarse_factor_.factorize(coarse_matrix_);
  rc_.resize(m);
  ec_.resize(m);
  const bool factorised = coarse_factor_.info() == Eigen::Success;
  if (!factorised) coarse_signature_ = 0;  // never reuse a failed factorisation
  return factorised;
}

void ConjugateGradient::restrict_residual(const Real* r) {
  const Index m = static_cast<Index>(rc_.size());
#pragma omp for schedule(static)
  for (Index big = 0; big < m; ++big) {
    Real s = 0;
    for (Index k = aggregate_start_[big]; k < aggregate_start_[big + 1]; ++k) s += r[aggregate_rows_[k]];
    rc_[big] = s;
  }
}

SolveStats ConjugateGradient::solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                    const CoarseSpace& coarse) {
  SolveStats stats;
  const Index n = a.n;
  if (n == 0) return stats;
  const Index* row = a.row_start.data();
  const Real* val = a.value.data();
  inverse_diagonal_.resize(n);
  r_.resize(n);
  p_.resize(n);
  q_.resize(n);
  Real* dinv = inverse_diagonal_.data();
  Real* r = r_.data();
  Real* p = p_.data();
  Real* q = q_.data();
  Real* xs = x.data();
  const Real* bs = b.data();

  // r = b - A x, the diagonal, |b|^2
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) q[i] = 0;
  symmetric_product(a, xs, q, partial_);
  const Real b_norm2 = deterministic_sum(n, partial_, [&](Index i) {
    dinv[i] = 1 / val[row[i]];  // the diagonal comes first in each row (CsrMatrix)
    r[i] = bs[i] - q[i];
    p[i] = 0;
    return bs[i] * bs[i];
  });
  const Real threshold2 = settings_.tolerance * settings_.tolerance * b_norm2;
  Real rr = deterministic_sum(n, partial_, [&](Index i) { return r[i] * r[i]; });
  if (b_norm2 == 0 || rr <= threshold2) {
    stats.relative_residual = b_norm2 > 0 ? std::sqrt(rr / b_norm2) : 0;
    if (b_norm2 == 0) x.setZero();
    return stats;
  }
  const bool coarse_level = setup_coarse(a, coarse);
  // z = M^-1 r = D^-1 r (+ Z E^-1 Z^T r); r . z = sum r^2 / d (+ rc . ec)
  Real rz = deterministic_sum(n, partial_, [&](Index i) { return r[i] * r[i] * dinv[i]; });
  if (coarse_level) {
#pragma omp parallel
    restrict_residual(r);
    ec_ = coarse_factor_.solve(rc_);
    rz += rc_.dot(ec_);
  }
  // The iterations run in one parallel region: its threads share the work of every pass and each adds up the
  // same block sums in the same order, so that all take the same decisions. Every pass over the rows is cut
  // into the blocks of the product and scheduled alike, so that a thread keeps the same rows from pass to
  // pass and their cache lines stay in its core's cache (moving them between the cores made the vector
  // passes 2.5 times slower on 2 threads than on 1); the coarse solve is done by thread 0, which keeps the
  // coarse factor in its cache.
  const ProductBlocks blocks(a);
  product_partial_.assign(blocks.count, 0);
  update_partial_.assign(2 * blocks.count, 0);
  Real* pq_partial = product_partial_.data();
  Real* rr_partial = update_partial_.data();
  Real coarse_dot = 0;
  Index iterations = 0;
  bool converged = false;
#pragma omp parallel
  {
    Real beta = 0, rz_local = rz, rr_local = rr;
    for (Index it = 1; it <= settings_.max_iterations; ++it) {
      // p = z + beta p and q = 0, block by block inside the product's first phase; then q = A p and p . q
      if (coarse_level) {
        const Real* ec = ec_.data();
        symmetric_product_in_region(a, blocks, p, q, pq_partial, [&](Index first, Index last) {
          for (Index i = first; i < last; ++i) {
            p[i] = dinv[i] * r[i] + ec[aggregate_[i]] + beta * p[i];
            q[i] = 0;
          }
        });
      } else {
        symmetric_product_in_region(a, blocks, p, q, pq_partial, [&](Index first, Index last) {
          for (Index i = first; i < last; ++i) {
            p[i] = dinv[i] * r[i] + beta * p[i];
            q[i] = 0;
          }
        });
      }
      const Real alpha = rz_local / sum_in_order(pq_partial, blocks.count);
      // x += alpha p; r -= alpha q; r . D^-1 r and r . r in one pass
#pragma omp for schedule(static)
      for (Index k = 0; k < blocks.count; ++k) {
        Real s_rz = 0, s_rr = 0;
        for (Index i = k * blocks.size, end = std::min(n, i + blocks.size); i < end; ++i) {
          xs[i] += alpha * p[i];
          r[i] -= alpha * q[i];
          s_rz += r[i] * r[i] * dinv[i];
          s_rr += r[i] * r[i];
        }
        rr_partial[2 * k] = s_rz;
        rr_partial[2 * k + 1] = s_rr;
      }
      Real rz_new = sum_in_order(rr_partial, blocks.count, 2);
      rr_local = sum_in_order(rr_partial + 1, blocks.count, 2);
      if (rr_local <= threshold2 || it == settings_.max_iterations) {
#pragma omp single
        {
          iterations = it;
          converged = rr_local <= threshold2;
          rr = rr_local;
        }
        break;
      }
      if (coarse_level) {
        restrict_residual(r);
#pragma omp masked
        {
          ec_ = coarse_factor_.solve(rc_);
          coarse_dot = rc_.dot(ec_);
        }
#pragma omp barrier
        rz_new += coarse_dot;
      }
      beta = rz_new / rz_local;
      rz_local = rz_new;
    }
  }
  stats.iterations = iterations;
  stats.relative_residual = std::sqrt(rr / b_norm2);
  stats.converged = converged;
  return stats;
}

}  // namespace mps
