#pragma once
// Conjugate gradients for a symmetric positive definite sparse matrix with three right-hand sides
// at once (the x, y and z of a mesh), preconditioned by a block-Jacobi incomplete Cholesky
// factorisation without fill, IC(0) (Meijerink and van der Vorst 1977): A ≈ L Lᵀ on the pattern
// of A's lower triangle, inside each of a fixed number of contiguous row blocks (couplings
// between blocks are dropped, so the blocks' triangular solves run in parallel). The block count
// depends on the matrix size only, and every reduction is summed block by block in order, so the
// result does not depend on the number of threads. Internal to basso_core (mesh_smooth.cpp).

#include <array>
#include <cstdint>
#include <vector>

namespace basso::detail {

// Compressed sparse rows, columns sorted within each row, the full symmetric pattern stored.
struct CsrMatrix {
  int n = 0;
  std::vector<int> start;  // n + 1 row starts
  std::vector<std::uint32_t> col;
  std::vector<double> value;
};

// The block-Jacobi IC(0) factor: `lower` holds L's rows (diagonal last), `upper` holds Lᵀ's rows
// (diagonal first), both in float (the preconditioner needs no more), each diagonal entry stored
// as its reciprocal 1 / L_ii.
struct IncompleteCholesky {
  std::vector<int> block_start;  // blocks + 1 row starts
  std::vector<int> lower_start, upper_start;
  std::vector<std::uint32_t> lower_col, upper_col;
  std::vector<float> lower_value, upper_value;
};

// Row blocks for an n-row matrix: about one per 32 768 rows, at most 16, at least 1.
int pcg_blocks(int n);

// IC(0) of `a` in `blocks` row blocks. A pivot that is not positive (a vertex no triangle area
// reaches: an all-zero row, or rounding on a badly conditioned row) is replaced by the diagonal,
// or by 1 where that is not positive either, so the preconditioner stays positive definite.
// `workers` threads (>= 1) factor the blocks.
IncompleteCholesky incomplete_cholesky(const CsrMatrix& a, int blocks, int workers);

struct Pcg3Stats {
  std::array<int, 3> iterations{};  // iterations until each column met the tolerance
  std::array<double, 3> residual{};  // final ‖r‖ / ‖b‖ per column (0 for a zero right-hand side)
};

// Solves A X = B for the n × 3 row-interleaved B (b[3i + k]) from X = `x`'s initial value,
// stopping each column when ‖r‖ / ‖b‖ <= tolerance or after max_iterations. `workers` threads
// (>= 1) share the blocks.
Pcg3Stats solve_pcg3(const CsrMatrix& a, const IncompleteCholesky& ic, const std::vector<double>& b,
                     std::vector<double>& x, double tolerance, int max_iterations, int workers);

}  // namespace basso::detail
