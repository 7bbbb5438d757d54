#include "mps/pressure/conjugate_gradient.hpp"

#include <algorithm>
#include <cmath>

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

/// Row i of A times v, with four independent partial sums (the additions of one sum form a chain whose
/// latency, not the memory, bounds a single-accumulator loop), added in a fixed order.
inline Real row_times(const Index* row, const Index* col, const Real* val, const Real* v, Index i) {
  Real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  Index k = row[i];
  const Index end = row[i + 1];
  for (; k + 4 <= end; k += 4) {
    s0 += val[k] * v[col[k]];
    s1 += val[k + 1] * v[col[k + 1]];
    s2 += val[k + 2] * v[col[k + 2]];
    s3 += val[k + 3] * v[col[k + 3]];
  }
  for (; k < end; ++k) s0 += val[k] * v[col[k]];
  return (s0 + s1) + (s2 + s3);
}

/// Whether the compressed column-major matrix e has exactly the pattern of the sorted rows.
bool pattern_matches(const Eigen::SparseMatrix<Real>& e,
                     const std::vector<std::vector<std::pair<Index, Real>>>& rows) {
  Index at = 0;
  for (Index big = 0; big < static_cast<Index>(rows.size()); ++big) {
    if (e.outerIndexPtr()[big] != at) return false;
    for (const auto& entry : rows[big])
      if (e.innerIndexPtr()[at++] != entry.first) return false;
  }
  return true;
}

}  // namespace

bool ConjugateGradient::setup_coarse(const CsrMatrix& a, const CoarseSpace& coarse) {
  const Index n = a.n, m = coarse.n_aggregates;
  if (!two_level_ || m < 2 || static_cast<Index>(coarse.aggregate_of_row.size()) != n) return false;
  aggregate_ = coarse.aggregate_of_row.data();
  // rows grouped by aggregate (counting sort, rows in increasing order within an aggregate)
  aggregate_start_.assign(m + 1, 0);
  for (Index i = 0; i < n; ++i) ++aggregate_start_[aggregate_[i] + 1];
  for (Index k = 0; k < m; ++k) aggregate_start_[k + 1] += aggregate_start_[k];
  aggregate_rows_.resize(n);
  {
    std::vector<Index> fill(aggregate_start_.begin(), aggregate_start_.end() - 1);
    for (Index i = 0; i < n; ++i) aggregate_rows_[fill[aggregate_[i]]++] = i;
  }
  // E = Z^T A Z: E_IJ = sum of a_ij over i in I, j in J; each aggregate's row is accumulated by one thread,
  // which finds an entry through a marker array over the aggregates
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
          entries[slot[j]].second += a.value[e];
        }
      }
      for (const auto& entry : entries) slot[entry.first] = -1;
      std::sort(entries.begin(), entries.end(),
                [](const auto& u, const auto& v) { return u.first < v.first; });
    }
  }
  // E is symmetric: row I is column I, written straight into the compressed column-major arrays
  Index nonzeros = 0;
  for (const auto& entries : coarse_rows_) nonzeros += static_cast<Index>(entries.size());
  const bool same_pattern = coarse_matrix_.rows() == m && coarse_matrix_.nonZeros() == nonzeros &&
                            pattern_matches(coarse_matrix_, coarse_rows_);
  if (!same_pattern) {
    coarse_matrix_.resize(m, m);
    coarse_matrix_.resizeNonZeros(nonzeros);
    Index at = 0;
    for (Index big = 0; big < m; ++big) {
      coarse_matrix_.outerIndexPtr()[big] = at;
      for (const auto& [j, v] : coarse_rows_[big]) coarse_matrix_.innerIndexPtr()[at++] = j;
    }
    coarse_matrix_.outerIndexPtr()[m] = at;
  }
  {
    Index at = 0;
    for (const auto& entries : coarse_rows_)
      for (const auto& [j, v] : entries) coarse_matrix_.valuePtr()[at++] = v;
  }
  // the ordering and symbolic analysis are kept while the coarse pattern does not change
  if (!same_pattern || !coarse_analysed_) {
    coarse_factor_.analyzePattern(coarse_matrix_);
    coarse_analysed_ = true;
  }
  coarse_factor_.factorize(coarse_matrix_);
  rc_.resize(m);
  ec_.resize(m);
  return coarse_factor_.info() == Eigen::Success;
}

void ConjugateGradient::coarse_solve(const Real* r) {
  const Index m = static_cast<Index>(rc_.size());
#pragma omp parallel for schedule(static)
  for (Index big = 0; big < m; ++big) {
    Real s = 0;
    for (Index k = aggregate_start_[big]; k < aggregate_start_[big + 1]; ++k) s += r[aggregate_rows_[k]];
    rc_[big] = s;
  }
  ec_ = coarse_factor_.solve(rc_);
}

SolveStats ConjugateGradient::solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                    const CoarseSpace& coarse) {
  SolveStats stats;
  const Index n = a.n;
  if (n == 0) return stats;
  const Index* row = a.row_start.data();
  const Index* col = a.column.data();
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
  const Real b_norm2 = deterministic_sum(n, partial_, [&](Index i) {
    dinv[i] = 1 / val[row[i]];  // the diagonal comes first in each row (CsrMatrix)
    r[i] = bs[i] - row_times(row, col, val, xs, i);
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
  auto apply_coarse = [&]() -> Real {
    if (!coarse_level) return 0;
    coarse_solve(r);
    return rc_.dot(ec_);
  };
  Real rz = deterministic_sum(n, partial_, [&](Index i) { return r[i] * r[i] * dinv[i]; }) + apply_coarse();
  const Real* ec = ec_.data();
  Real beta = 0;
  for (Index it = 1; it <= settings_.max_iterations; ++it) {
    // p = z + beta p; q = A p; p . q
    if (coarse_level) {
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i) p[i] = dinv[i] * r[i] + ec[aggregate_[i]] + beta * p[i];
    } else {
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i) p[i] = dinv[i] * r[i] + beta * p[i];
    }
    const Real pq = deterministic_sum(n, partial_, [&](Index i) {
      const Real s = row_times(row, col, val, p, i);
      q[i] = s;
      return p[i] * s;
    });
    const Real alpha = rz / pq;
    // x += alpha p; r -= alpha q; r . D^-1 r and r . r in one pass
    Real rz_new = 0;
    rr = 0;
    {
      const Index blocks = (n + block - 1) / block;
      partial_.assign(2 * blocks, 0);
#pragma omp parallel for schedule(static)
      for (Index kb = 0; kb < blocks; ++kb) {
        Real s_rz = 0, s_rr = 0;
        const Index end = std::min(n, (kb + 1) * block);
        for (Index i = kb * block; i < end; ++i) {
          xs[i] += alpha * p[i];
          r[i] -= alpha * q[i];
          s_rz += r[i] * r[i] * dinv[i];
          s_rr += r[i] * r[i];
        }
        partial_[2 * kb] = s_rz;
        partial_[2 * kb + 1] = s_rr;
      }
      for (Index kb = 0; kb < blocks; ++kb) rz_new += partial_[2 * kb], rr += partial_[2 * kb + 1];
    }
    stats.iterations = it;
    if (rr <= threshold2) break;
    rz_new += apply_coarse();
    beta = rz_new / rz;
    rz = rz_new;
  }
  stats.relative_residual = std::sqrt(rr / b_norm2);
  stats.converged = rr <= threshold2;
  return stats;
}

}  // namespace mps
