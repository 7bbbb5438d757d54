#include "mps/pressure/conjugate_gradient.hpp"

#include <algorithm>
#include <cmath>

#include "mps/core/parallel.hpp"

namespace mps {

namespace {

/// Entries of the coarse Cholesky factor from which its triangular solves run on two threads; smaller factors
/// are solved by thread 0 alone, where the extra barrier and the halves' imbalance would outweigh half the
/// substitutions (the value is a guess below the smallest measured factor). Measured with 2 threads on the
/// Lobovsky dam break (about 500 aggregates, 7 500 entries): the coarse part of the 400 solves took 0.14 to
/// 0.18 s on two threads against 0.22 s on one; on the wave tank (6 300 aggregates, 120 000 entries) the
/// whole solve 4 to 8% less.
constexpr Index kTwoThreadCoarseEntries = 4096;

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

/// Sum of f(i) over the n rows, cut into the product's blocks (scheduled like every other pass, so that each
/// thread keeps its rows) and added up in block order: the same bits whatever the number of threads.
template <class F>
Real block_sum(const ProductBlocks& blocks, Index n, std::vector<Real>& partial, F&& f) {
  partial.assign(blocks.count, 0);
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < blocks.count; ++k) {
    Real s = 0;
    for (Index i = k * blocks.size, end = std::min(n, i + blocks.size); i < end; ++i) s += f(i);
    partial[k] = s;
  }
  Real total = 0;
  for (Real s : partial) total += s;
  return total;
}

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
                                 Real* q_out, Real* partial, SpinBarrier& barrier, Prepare&& prepare = {}) {
  const Real* __restrict v = v_in;
  Real* __restrict q = q_out;
  const Index n = a.n;
  const Index* __restrict row = a.row_start.data();
  const Index* __restrict col = a.column.data();
  const Real* __restrict val = a.value.data();
  const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
  for (Index phase = 0; phase < 2; ++phase) {
    // the blocks phase, phase + 2, .. of this thread under schedule(static), then the barrier
    const auto [first_block, last_block] = static_chunk((blocks.count - phase + 1) / 2, thread, threads);
    for (Index b = phase + 2 * first_block; b < phase + 2 * last_block; b += 2) {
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
    barrier.wait();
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
  SpinBarrier barrier;
#pragma omp parallel
  {
    reset_in_region(barrier);
    symmetric_product_in_region(a, blocks, v, q, partial.data(), barrier);
  }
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
  // the symbolic analysis (in the aggregates' own order: no fill-reducing reordering) is kept while the
  // coarse pattern does not change
  if (!factorise_coarse(!same_pattern || !coarse_analysed_)) {
    coarse_signature_ = 0;  // never reuse a failed factorisation
    return false;
  }
  const auto& l = coarse_factor_.matrixL().nestedExpression();
  // the two halves of the numbering are solved apart where the factor keeps them apart and is large enough
  // to pay for the two extra barriers and the imbalance of the halves (see kTwoThreadCoarseEntries)
  const Index first = coarse.parts[0], second = coarse.parts[1];
  bool apart = first > 0 && second > 0 && first + second + coarse.parts[2] == m &&
               l.nonZeros() >= kTwoThreadCoarseEntries;
  for (Index j = 0; apart && j < first; ++j)
    for (Index k = l.outerIndexPtr()[j]; k < l.outerIndexPtr()[j + 1]; ++k)
      if (const Index i = l.innerIndexPtr()[k]; i >= first && i < first + second) apart = false;
  coarse_parts_ =
      apart ? std::array<Index, 3>{first, second, m - first - second} : std::array<Index, 3>{m, 0, 0};
  separator_sum_.assign(2 * static_cast<std::size_t>(coarse_parts_[2]), 0);
  return true;
}

bool ConjugateGradient::factorise_coarse(bool analyse) {
  if (analyse) {
    coarse_factor_.analyzePattern(coarse_matrix_);
    coarse_analysed_ = true;
  }
  coarse_factor_.factorize(coarse_matrix_);
  rc_.resize(coarse_matrix_.rows());
  ec_.resize(coarse_matrix_.rows());
  return coarse_factor_.info() == Eigen::Success;
}

void ConjugateGradient::save_state(StateWriter& w) const {
  w.section("conjugate gradient");
  w.put(coarse_analysed_);
  w.put(coarse_signature_);
  w.put(coarse_age_);
  w.put(coarse_parts_);
  if (!coarse_analysed_) return;
  const auto& e = coarse_matrix_;
  w.put<Index>(static_cast<Index>(e.rows()));
  w.put_vector(std::vector<int>(e.outerIndexPtr(), e.outerIndexPtr() + e.rows() + 1));
  w.put_vector(std::vector<int>(e.innerIndexPtr(), e.innerIndexPtr() + e.nonZeros()));
  w.put_vector(std::vector<Real>(e.valuePtr(), e.valuePtr() + e.nonZeros()));
}

void ConjugateGradient::load_state(StateReader& r) {
  r.section("conjugate gradient");
  r.get(coarse_analysed_);
  r.get(coarse_signature_);
  r.get(coarse_age_);
  r.get(coarse_parts_);
  if (!coarse_analysed_) return;
  const auto m = r.get<Index>();
  std::vector<int> outer, inner;
  std::vector<Real> value;
  r.get_vector(outer);
  r.get_vector(inner);
  r.get_vector(value);
  if (m < 0 || outer.size() != static_cast<std::size_t>(m) + 1 || inner.size() != value.size() ||
      outer.back() != static_cast<int>(inner.size()))
    throw StateError("the checkpoint's coarse matrix is damaged");
  coarse_matrix_.resize(m, m);
  coarse_matrix_.resizeNonZeros(static_cast<Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), coarse_matrix_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), coarse_matrix_.innerIndexPtr());
  std::copy(value.begin(), value.end(), coarse_matrix_.valuePtr());
  // the factor the solves go on with; a failed one (signature 0) is never reused, but its analysis is
  factorise_coarse(true);
  separator_sum_.assign(2 * static_cast<std::size_t>(coarse_parts_[2]), 0);
}

namespace {

/// Forward substitution L y = y over the columns [begin, end) of the CSC factor (diagonal first in each
/// column): terms for the rows below `held` go to y, those for the rows from `held` on to held_sum.
void forward_columns(const Eigen::SparseMatrix<Real>& l, Index begin, Index end, Index held, Real* y,
                     Real* held_sum) {
  const auto* start = l.outerIndexPtr();
  const auto* row = l.innerIndexPtr();
  const Real* value = l.valuePtr();
  for (Index j = begin; j < end; ++j) {
    const Real yj = y[j] /= value[start[j]];
    for (Index k = start[j] + 1; k < start[j + 1]; ++k) {
      const Index i = row[k];
      if (i < held)
        y[i] -= value[k] * yj;
      else
        held_sum[i - held] -= value[k] * yj;
    }
  }
}

/// Backward substitution L^T x = y over the columns [begin, end), last to first, in place in y.
void backward_columns(const Eigen::SparseMatrix<Real>& l, Index begin, Index end, Real* y) {
  const auto* start = l.outerIndexPtr();
  const auto* row = l.innerIndexPtr();
  const Real* value = l.valuePtr();
  for (Index j = end - 1; j >= begin; --j) {
    Real s = y[j];
    for (Index k = start[j] + 1; k < start[j + 1]; ++k) s -= value[k] * y[row[k]];
    y[j] = s / value[start[j]];
  }
}

}  // namespace

Real ConjugateGradient::coarse_solve_in_region(const Real* r) {
  // rc = Z^T r and ec = E^-1 rc = L^-T L^-1 rc. The two halves of the nested-dissection numbering are
  // independent until the separator: thread 0 restricts and substitutes the first, thread 1 (0 when alone)
  // the second, each keeping its terms for the separator's rows apart; thread 0 then adds them in a fixed
  // order and solves the separator; the halves' backward substitutions are again independent. The same
  // operations in the same order whatever the number of threads.
  const auto& l = coarse_factor_.matrixL().nestedExpression();
  const Index first = coarse_parts_[0], second = coarse_parts_[1], separator = coarse_parts_[2];
  const Index held = first + second, m = held + separator;
  const int thread = omp_get_thread_num();
  const int second_thread = std::min(1, omp_get_num_threads() - 1);
  Real* rc = rc_.data();
  Real* ec = ec_.data();
  const auto restrict_range = [&](Index begin, Index end) {
    for (Index big = begin; big < end; ++big) {
      Real s = 0;
      for (Index k = aggregate_start_[big]; k < aggregate_start_[big + 1]; ++k) s += r[aggregate_rows_[k]];
      rc[big] = s;
      ec[big] = s;
    }
  };
  const auto dot_range = [&](Index begin, Index end) {
    Real s = 0;
    for (Index big = begin; big < end; ++big) s += rc[big] * ec[big];
    return s;
  };
  if (separator == 0 && second == 0) {  // one thread solves, after all have restricted their rows
    const auto [begin, end] = static_chunk(m, thread, omp_get_num_threads());
    restrict_range(begin, end);
    barrier_.wait();
    if (thread == 0) {
      forward_columns(l, 0, m, m, ec, nullptr);
      backward_columns(l, 0, m, ec);
      coarse_dot_ = {dot_range(0, m), 0, 0};
    }
    barrier_.wait();
    return coarse_dot_[0];
  }
  Real* first_sum = separator_sum_.data();
  Real* second_sum = first_sum + separator;
  if (thread == 0) {
    restrict_range(0, first);
    std::fill(first_sum, first_sum + separator, 0.0);
    forward_columns(l, 0, first, held, ec, first_sum);
  }
  if (thread == second_thread) {
    restrict_range(first, held);
    std::fill(second_sum, second_sum + separator, 0.0);
    forward_columns(l, first, held, held, ec, second_sum);
  }
  if (thread == 0) restrict_range(held, m);
  barrier_.wait();
  if (thread == 0) {
    for (Index s = 0; s < separator; ++s) ec[held + s] = ec[held + s] + first_sum[s] + second_sum[s];
    forward_columns(l, held, m, m, ec, nullptr);
    backward_columns(l, held, m, ec);
  }
  barrier_.wait();
  if (thread == 0) {
    backward_columns(l, 0, first, ec);
    coarse_dot_[0] = dot_range(0, first);
    coarse_dot_[2] = dot_range(held, m);
  }
  if (thread == second_thread) {
    backward_columns(l, first, held, ec);
    coarse_dot_[1] = dot_range(first, held);
  }
  barrier_.wait();
  return coarse_dot_[0] + coarse_dot_[1] + coarse_dot_[2];
}

Eigen::VectorXd ConjugateGradient::coarse_correction(const CsrMatrix& a, const CoarseSpace& coarse,
                                                     const Eigen::VectorXd& r) {
  if (!setup_coarse(a, coarse)) return {};
#pragma omp parallel
  {
    reset_in_region(barrier_);
    coarse_solve_in_region(r.data());
  }
  return ec_;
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
  const ProductBlocks blocks(a);
  partial_.assign(blocks.count, 0);
#pragma omp parallel
  {
    reset_in_region(barrier_);
    symmetric_product_in_region(a, blocks, xs, q, partial_.data(), barrier_,
                                [&](Index first, Index last) { std::fill(q + first, q + last, 0.0); });
  }
  const Real b_norm2 = block_sum(blocks, n, partial_, [&](Index i) {
    dinv[i] = 1 / val[row[i]];  // the diagonal comes first in each row (CsrMatrix)
    r[i] = bs[i] - q[i];
    p[i] = 0;
    return bs[i] * bs[i];
  });
  const Real threshold2 = settings_.tolerance * settings_.tolerance * b_norm2;
  Real rr = block_sum(blocks, n, partial_, [&](Index i) { return r[i] * r[i]; });
  if (b_norm2 == 0 || rr <= threshold2) {
    stats.relative_residual = b_norm2 > 0 ? std::sqrt(rr / b_norm2) : 0;
    if (b_norm2 == 0) x.setZero();
    return stats;
  }
  const bool coarse_level = setup_coarse(a, coarse);
  if (coarse_level) {
    stats.coarse_aggregates = coarse.n_aggregates;
    stats.coarse_factor_entries = coarse_factor_.matrixL().nestedExpression().nonZeros();
    stats.coarse_factorised = coarse_age_ == 1;
    stats.coarse_split = coarse_solve_split();
  }
  // z = M^-1 r = D^-1 r (+ Z E^-1 Z^T r); r . z = sum r^2 / d (+ rc . ec)
  Real rz = block_sum(blocks, n, partial_, [&](Index i) { return r[i] * r[i] * dinv[i]; });
  if (coarse_level) {
    Real coarse_dot = 0;
#pragma omp parallel
    {
      reset_in_region(barrier_);
      const Real dot = coarse_solve_in_region(r);
#pragma omp masked
      coarse_dot = dot;
    }
    rz += coarse_dot;
  }
  // The iterations run in one parallel region: its threads share the work of every pass and each adds up the
  // same block sums in the same order, so that all take the same decisions. Every pass over the rows is cut
  // into the blocks of the product and scheduled alike, so that a thread keeps the same rows from pass to
  // pass and their cache lines stay in its core's cache (moving them between the cores made the vector
  // passes 2.5 times slower on 2 threads than on 1); the coarse solve runs on two threads, one per half of
  // the aggregates (coarse_solve_in_region).
  product_partial_.assign(blocks.count, 0);
  update_partial_.assign(2 * blocks.count, 0);
  Real* pq_partial = product_partial_.data();
  Real* rr_partial = update_partial_.data();
  Index iterations = 0;
  bool converged = false;
#pragma omp parallel
  {
    reset_in_region(barrier_);
    const auto [first_block, last_block] =
        static_chunk(blocks.count, omp_get_thread_num(), omp_get_num_threads());
    Real beta = 0, rz_local = rz, rr_local = rr;
    for (Index it = 1; it <= settings_.max_iterations; ++it) {
      // p = z + beta p and q = 0, block by block inside the product's first phase; then q = A p and p . q
      if (coarse_level) {
        const Real* ec = ec_.data();
        symmetric_product_in_region(a, blocks, p, q, pq_partial, barrier_, [&](Index first, Index last) {
          for (Index i = first; i < last; ++i) {
            p[i] = dinv[i] * r[i] + ec[aggregate_[i]] + beta * p[i];
            q[i] = 0;
          }
        });
      } else {
        symmetric_product_in_region(a, blocks, p, q, pq_partial, barrier_, [&](Index first, Index last) {
          for (Index i = first; i < last; ++i) {
            p[i] = dinv[i] * r[i] + beta * p[i];
            q[i] = 0;
          }
        });
      }
      const Real alpha = rz_local / sum_in_order(pq_partial, blocks.count);
      // x += alpha p; r -= alpha q; r . D^-1 r and r . r in one pass
      for (Index k = first_block; k < last_block; ++k) {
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
      barrier_.wait();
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
      if (coarse_level) rz_new += coarse_solve_in_region(r);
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
