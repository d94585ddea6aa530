#pragma once
// Discrete Poisson equation with Neumann boundaries on a rows × cols grid, solved exactly with the
// discrete cosine transform (FFTW3 float REDFT10 / REDFT01), and the gradient / divergence pair
// it inverts. Used by the gradient-domain relief (Wang 2011, eq. 3.7) and anything else that
// integrates a gradient field.
//
// Discretisation (all three functions agree, so solve(divergence(forward_gradient(u))) == u up
// to a constant, to float rounding):
//   gx(r, c) = u(r, c+1) − u(r, c)  for c < cols−1, and 0 in the last column;
//   gy(r, c) = u(r+1, c) − u(r, c)  for r < rows−1, and 0 in the last row;      (Wang eq. 3.1–3.2)
//   div(r, c) = gx(r, c) − gx(r, c−1) + gy(r, c) − gy(r−1, c), with gx, gy taken as 0 outside
//               the edges that exist (c−1 < 0, c = cols−1, r−1 < 0, r = rows−1).
// div = −Dᵀg for the forward-difference operator D, so the solution u of L u = div with the
// Neumann Laplacian L = −DᵀD is the least-squares integral of (gx, gy): argmin ‖Du − g‖².

#include <span>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"

namespace basso {

struct GradientField {
  int rows = 0;
  int cols = 0;
  std::vector<float> gx;  // row-major rows × cols, u(r, c+1) − u(r, c); last column 0
  std::vector<float> gy;  // row-major rows × cols, u(r+1, c) − u(r, c); last row 0
};

// Forward differences of u (rows × cols, row-major). invalid_argument when rows or cols < 1 or
// u.size() != rows × cols.
Result<GradientField> forward_gradient(int rows, int cols, std::span<const float> u);

// The divergence of a gradient field in the discretisation above (values of gx in the last
// column and of gy in the last row are ignored). invalid_argument on mismatched sizes.
Result<std::vector<float>> divergence(const GradientField& gradient);

struct PoissonOptions {
  // Threads for the DCTs. 0 = one per hardware thread. Range [0, 256].
  int threads = 0;
  // Polled between the four DCT passes: once cancelled, solve_poisson_neumann returns
  // ErrorCode::cancelled. Default: a token nobody cancels.
  CancelToken cancel;
};

// How FFTW plans a transform length the first time it is needed (process-wide; plans are cached
// per length and planning mode, so switching never throws work away).
enum class FftPlanning {
  estimate,  // default: planning costs microseconds — right for one-shot CLI runs
  measure,   // FFTW times candidate algorithms once per length (~0.4 s each on the 2-core
            // reference machine) for transforms ~2× faster — right for the daemon and benchmarks
};
void set_fft_planning(FftPlanning planning);
FftPlanning fft_planning();

// Solves L u = divergence (L = Neumann Laplacian above) exactly via DCT: the component of
// `divergence` along the constant vector (which no u can produce) is dropped, and the returned
// u has zero mean. Any size ≥ 1 × 1 (odd, prime, 1 × N, N × 1). FFTW plans are made once per
// size and thread count and cached (thread-safe; at most a few sizes are kept).
// Errors: invalid_argument for rows or cols < 1, a size mismatch, or non-finite input;
// cancelled when options.cancel was cancelled.
Result<std::vector<float>> solve_poisson_neumann(int rows, int cols,
                                                 std::span<const float> divergence,
                                                 const PoissonOptions& options = {});

}  // namespace basso
