// Block-Jacobi IC(0)-preconditioned conjugate gradients on three right-hand sides (sparse_pcg.h).
//
// Each iteration is two passes over the row blocks. Pass 1 forms w = A z and, from it, the new
// search direction and its image without a second product: p ← z + βp, q ← w + βq (= A p), and
// the per-column p·q. Pass 2 steps x and r by α, measures ‖r‖, and applies the preconditioner
// z = (L Lᵀ)⁻¹ r block by block (forward then backward substitution), summing r·z. The matrix
// and the vectors are read in float (the CG stopping rule asks for 1e-3 or so); the reductions
// are summed in double.
#include "sparse_pcg.h"

#include <algorithm>
#include <cmath>

#include "parallel_rows.h"

namespace basso::detail {
namespace {

using Sums = std::array<double, 6>;  // per column; some passes use [3, 6) for a second sum

// One row of the three right-hand sides, padded to four floats (one SSE register).
struct alignas(16) Lanes {
  float v[4] = {0, 0, 0, 0};
};
Lanes operator+(Lanes a, const Lanes& b) {
  for (int c = 0; c < 4; ++c) a.v[c] += b.v[c];
  return a;
}
Lanes operator-(Lanes a, const Lanes& b) {
  for (int c = 0; c < 4; ++c) a.v[c] -= b.v[c];
  return a;
}
Lanes operator*(const Lanes& a, Lanes b) {
  for (int c = 0; c < 4; ++c) b.v[c] *= a.v[c];
  return b;
}
Lanes operator*(float s, Lanes b) {
  for (int c = 0; c < 4; ++c) b.v[c] *= s;
  return b;
}
Lanes& operator+=(Lanes& a, const Lanes& b) { return a = a + b; }
void add_products(Sums& s, const Lanes& a, const Lanes& b) {
  for (std::size_t c = 0; c < 3; ++c) s[c] += double(a.v[c]) * b.v[c];
}

// Σ_{k < j} L_ik L_jk over the columns the computed part of row i and row j's strict lower part
// share (both sorted).
double shared_sum(const std::uint32_t* ci, const double* vi, int ni, const std::uint32_t* cj,
                  const double* vj, int nj) {
  double s = 0;
  for (int p = 0, q = 0; p < ni && q < nj;) {
    if (ci[p] < cj[q])
      ++p;
    else if (cj[q] < ci[p])
      ++q;
    else
      s += vi[p++] * vj[q++];
  }
  return s;
}

}  // namespace

int pcg_blocks(int n) { return std::clamp(n / 32768, 1, 16); }

IncompleteCholesky incomplete_cholesky(const CsrMatrix& a, int blocks, int workers) {
  IncompleteCholesky ic;
  const int n = a.n;
  blocks = std::clamp(blocks, 1, std::max(1, n));
  ic.block_start.resize(static_cast<std::size_t>(blocks) + 1);
  for (int b = 0; b <= blocks; ++b)
    ic.block_start[static_cast<std::size_t>(b)] =
        static_cast<int>(static_cast<long long>(n) * b / blocks);
  // Lower pattern: row i's columns in [first row of i's block, i], the diagonal last.
  ic.lower_start.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> first(static_cast<std::size_t>(n));
  for (int i = 0, b = 0; i < n; ++i) {
    while (ic.block_start[static_cast<std::size_t>(b) + 1] <= i) ++b;
    first[static_cast<std::size_t>(i)] = ic.block_start[static_cast<std::size_t>(b)];
    int count = 1;
    for (int p = a.start[static_cast<std::size_t>(i)]; p < a.start[static_cast<std::size_t>(i) + 1];
         ++p) {
      const auto j = static_cast<int>(a.col[static_cast<std::size_t>(p)]);
      count += j < i && j >= first[static_cast<std::size_t>(i)];
    }
    ic.lower_start[static_cast<std::size_t>(i) + 1] =
        ic.lower_start[static_cast<std::size_t>(i)] + count;
  }
  const auto nnz = static_cast<std::size_t>(ic.lower_start[static_cast<std::size_t>(n)]);
  ic.lower_col.resize(nnz);
  std::vector<double> l(nnz);
  // Each block's rows refer only to rows of the same block: the blocks factor in parallel.
  auto factor_row = [&](int i) {
    const auto row = static_cast<std::size_t>(ic.lower_start[static_cast<std::size_t>(i)]);
    std::size_t at = row;
    double diagonal = 0;
    for (int p = a.start[static_cast<std::size_t>(i)]; p < a.start[static_cast<std::size_t>(i) + 1];
         ++p) {
      const auto j = static_cast<int>(a.col[static_cast<std::size_t>(p)]);
      const double v = a.value[static_cast<std::size_t>(p)];
      if (j == i) diagonal = v;
      if (j < i && j >= first[static_cast<std::size_t>(i)]) {
        // L_ij = (a_ij − Σ_{k<j} L_ik L_jk) / L_jj
        const auto rj = static_cast<std::size_t>(ic.lower_start[static_cast<std::size_t>(j)]);
        const auto dj =
            static_cast<std::size_t>(ic.lower_start[static_cast<std::size_t>(j) + 1]) - 1;
        const double s = shared_sum(&ic.lower_col[row], &l[row], static_cast<int>(at - row),
                                    &ic.lower_col[rj], &l[rj], static_cast<int>(dj - rj));
        ic.lower_col[at] = static_cast<std::uint32_t>(j);
        l[at++] = (v - s) / l[dj];
      }
    }
    double pivot = diagonal;
    for (std::size_t q = row; q < at; ++q) pivot -= l[q] * l[q];
    if (!(pivot > 0)) pivot = diagonal > 0 ? diagonal : 1.0;
    ic.lower_col[at] = static_cast<std::uint32_t>(i);
    l[at] = std::sqrt(pivot);
  };
  parallel_rows(blocks, workers, [&](int b0, int b1, int) {
    for (int i = ic.block_start[static_cast<std::size_t>(b0)];
         i < ic.block_start[static_cast<std::size_t>(b1)]; ++i)
      factor_row(i);
  });
  ic.lower_value.assign(l.begin(), l.end());
  for (int i = 0; i < n; ++i)  // the diagonal as its reciprocal: the solves multiply
    ic.lower_value[static_cast<std::size_t>(ic.lower_start[static_cast<std::size_t>(i) + 1]) - 1] =
        static_cast<float>(
            1.0 / l[static_cast<std::size_t>(ic.lower_start[static_cast<std::size_t>(i) + 1]) - 1]);
  // Lᵀ by rows: row j holds L_ij for i >= j, the diagonal first.
  ic.upper_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t q = 0; q < nnz; ++q) ++ic.upper_start[ic.lower_col[q] + 1];
  for (int i = 0; i < n; ++i)
    ic.upper_start[static_cast<std::size_t>(i) + 1] += ic.upper_start[static_cast<std::size_t>(i)];
  std::vector<int> fill(ic.upper_start.begin(), ic.upper_start.end() - 1);
  ic.upper_col.resize(nnz);
  ic.upper_value.resize(nnz);
  for (int i = 0; i < n; ++i)  // rows in order: each upper row gets its columns ascending
    for (int q = ic.lower_start[static_cast<std::size_t>(i)];
         q < ic.lower_start[static_cast<std::size_t>(i) + 1]; ++q) {
      const auto j = ic.lower_col[static_cast<std::size_t>(q)];
      const auto to = static_cast<std::size_t>(fill[j]++);
      ic.upper_col[to] = static_cast<std::uint32_t>(i);
      ic.upper_value[to] =
          ic.lower_col[static_cast<std::size_t>(q)] == static_cast<std::uint32_t>(i)
              ? ic.lower_value[static_cast<std::size_t>(q)]
              : static_cast<float>(l[static_cast<std::size_t>(q)]);
    }
  return ic;
}

Pcg3Stats solve_pcg3(const CsrMatrix& a, const IncompleteCholesky& ic, const std::vector<double>& b,
                     std::vector<double>& x, double tolerance, int max_iterations, int workers) {
  Pcg3Stats stats;
  const auto n = static_cast<std::size_t>(a.n);
  const int blocks = static_cast<int>(ic.block_start.size()) - 1;
  const std::vector<float> av(a.value.begin(), a.value.end());
  // Four lanes per row (x, y, z and an idle one) so each row's update is one vector operation.
  std::vector<Lanes> r(n), z(n), p(n), q(n);
  std::vector<Sums> part(static_cast<std::size_t>(blocks));
  auto rows = [&](int blk) {
    return std::pair{ic.block_start[static_cast<std::size_t>(blk)],
                     ic.block_start[static_cast<std::size_t>(blk) + 1]};
  };
  // Σ_k value[k]·v[col[k]] over [k0, k1).
  auto row_dot = [](const float* value, const std::uint32_t* col, int k0, int k1,
                    const std::vector<Lanes>& v) {
    Lanes s{};
    for (int k = k0; k < k1; ++k) s += value[k] * v[col[k]];
    return s;
  };
  // z = (L Lᵀ)⁻¹ r on block blk (forward, then backward substitution); returns r·z per column.
  auto precondition = [&](int blk) {
    const auto [r0, r1] = rows(blk);
    for (int i = r0; i < r1; ++i) {
      const int e = ic.lower_start[static_cast<std::size_t>(i) + 1] - 1;
      const Lanes s = r[std::size_t(i)] - row_dot(ic.lower_value.data(), ic.lower_col.data(),
                                                  ic.lower_start[std::size_t(i)], e, z);
      z[std::size_t(i)] = ic.lower_value[static_cast<std::size_t>(e)] * s;  // stored reciprocal
    }
    Sums rz{};
    for (int i = r1 - 1; i >= r0; --i) {
      const int f = ic.upper_start[static_cast<std::size_t>(i)];
      const Lanes s = z[std::size_t(i)] - row_dot(ic.upper_value.data(), ic.upper_col.data(), f + 1,
                                                  ic.upper_start[std::size_t(i) + 1], z);
      z[std::size_t(i)] = ic.upper_value[static_cast<std::size_t>(f)] * s;
      add_products(rz, r[std::size_t(i)], z[std::size_t(i)]);
    }
    return rz;
  };
  auto each_block = [&](auto&& body) {
    parallel_rows(blocks, workers, [&](int b0, int b1, int) {
      for (int blk = b0; blk < b1; ++blk) part[static_cast<std::size_t>(blk)] = body(blk);
    });
    Sums s{};
    for (const Sums& v : part)
      for (std::size_t k = 0; k < s.size(); ++k) s[k] += v[k];
    return s;
  };

  // r = b − A x (x's initial value), z = M⁻¹ r.
  const Sums bb = each_block([&](int blk) {
    const auto [r0, r1] = rows(blk);
    Sums s{};
    for (int i = r0; i < r1; ++i) {
      double ax[3] = {0, 0, 0};
      for (int k = a.start[std::size_t(i)]; k < a.start[std::size_t(i) + 1]; ++k)
        for (std::size_t c = 0; c < 3; ++c)
          ax[c] += a.value[std::size_t(k)] * x[3 * std::size_t{a.col[std::size_t(k)]} + c];
      for (std::size_t c = 0; c < 3; ++c) {
        const double bc = b[3 * std::size_t(i) + c];
        r[std::size_t(i)].v[c] = static_cast<float>(bc - ax[c]);
        s[c] += bc * bc;
      }
    }
    return s;
  });
  std::array<bool, 3> active{};
  for (std::size_t c = 0; c < 3; ++c) active[c] = bb[c] > 0;
  Sums rz = each_block(precondition);
  Lanes beta{};  // p and q start at 0, so the first pass gives p = z, q = A z
  for (int it = 0; it < max_iterations && (active[0] || active[1] || active[2]); ++it) {
    const Sums pq = each_block([&](int blk) {
      const auto [r0, r1] = rows(blk);
      Sums s{};
      for (int i = r0; i < r1; ++i) {
        const auto at = std::size_t(i);
        const Lanes w = row_dot(av.data(), a.col.data(), a.start[at], a.start[at + 1], z);
        p[at] = z[at] + beta * p[at];
        q[at] = w + beta * q[at];
        add_products(s, p[at], q[at]);
      }
      return s;
    });
    Lanes alpha{};
    std::array<double, 3> alpha_d{};
    for (std::size_t c = 0; c < 3; ++c) {
      if (active[c] && !(pq[c] > 0)) active[c] = false;  // breakdown: x is as good as it gets
      alpha_d[c] = active[c] ? rz[c] / pq[c] : 0.0;
      alpha.v[c] = static_cast<float>(alpha_d[c]);
    }
    // x += αp, r −= αq, then z = M⁻¹ r on the same block: [0, 3) r·z, [3, 6) r·r.
    const Sums sums = each_block([&](int blk) {
      const auto [r0, r1] = rows(blk);
      Sums rr{};
      for (int i = r0; i < r1; ++i) {
        const auto at = std::size_t(i);
        for (std::size_t c = 0; c < 3; ++c) x[3 * at + c] += alpha_d[c] * p[at].v[c];
        r[at] = r[at] - alpha * q[at];
        add_products(rr, r[at], r[at]);
      }
      Sums s = precondition(blk);
      for (std::size_t c = 0; c < 3; ++c) s[3 + c] = rr[c];
      return s;
    });
    for (std::size_t c = 0; c < 3; ++c) {
      if (!active[c]) continue;
      stats.iterations[c] = it + 1;
      stats.residual[c] = std::sqrt(sums[3 + c] / bb[c]);
      if (stats.residual[c] <= tolerance) active[c] = false;
      beta.v[c] = active[c] && rz[c] > 0 ? static_cast<float>(sums[c] / rz[c]) : 0.0f;
      rz[c] = sums[c];
    }
  }
  return stats;
}

}  // namespace basso::detail
