#pragma once
// Private: the smooth sunken relief's energy terms as matrix-free operators (sunken_relief.h).
// Gradients are forward differences per sample (poisson.h's D; 0 in the last column / row), so
// DᵀD is the Neumann Laplacian the DCT diagonalises.

#include <cstdint>
#include <memory>
#include <vector>

#include "basso/core/sunken_relief.h"

namespace basso::detail {

using Field = std::vector<double>;

struct SunkenProblem {
  int rows = 0, cols = 0;
  double pitch = 0.1;
  std::vector<std::uint8_t> figure;  // 1 = inside
  Field ex, ey;                      // edge weights: 1 where both ends are inside (E_d, E_L)
  Field wx, wy;                      // line-term edge weights (stroke neighbourhood, inside)
  Field depth_gx, depth_gy;          // A(∇z), scaled (E_d target)
  Field shade_gx, shade_gy;          // ∇I* (E_L target)
  Field line_gx, line_gy;            // ∇(−line_depth·L) (E_w target)
  double lx = 0, ly = 0, lz = 1;     // the light
  double c_d = 0, c_l = 0, c_w = 0, c_h = 0;  // w_t / N_t
  double n_d = 1, n_w = 1,
         n_h = 1;  // term counts: inside edges (E_d, E_L), line edges, inside samples
  double h_max = 3.0;
  // Linearisation of the shading at the previous iterate: I ≈ a + B h, per sample
  // a = lz·inv_s·pitch, B h = −inv_s·(lx Dx h + ly Dy h), inv_s = 1 / (pitch·√(1 + |∇h/pitch|²)).
  Field inv_s;
  std::size_t size() const {
    return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  }
};

void forward_x(const SunkenProblem& p, const double* h, double* out);
void forward_y(const SunkenProblem& p, const double* h, double* out);
// out += Dxᵀ g (resp. Dyᵀ g).
void adjoint_x_add(const SunkenProblem& p, const double* g, double* out);
void adjoint_y_add(const SunkenProblem& p, const double* g, double* out);

// Re-linearises the shading at h (sets inv_s).
void linearise_shading(SunkenProblem& p, const Field& h);
// Lambertian shading with the exact normalisation (no clamp), per sample.
Field shading(const SunkenProblem& p, const Field& h);

// The true energies at h (unweighted terms and the weighted total).
SunkenEnergies energies(const SunkenProblem& p, const Field& h);

// 2 Σ c_t A_tᵀ b_t.
Field gradient_rhs(const SunkenProblem& p);

// Approximately solves H h = rhs by PCG from h (warm start), preconditioned with the
// DCT-diagonal c₁μ + c₂μ² + rho (μ the eigenvalues of −Δ); sunken_pcg.cpp. One solver serves a
// whole relief: its buffers are allocated once, its operator re-read at every linearisation.
class SunkenPcg {
 public:
  SunkenPcg(int rows, int cols, int threads);
  ~SunkenPcg();
  SunkenPcg(const SunkenPcg&) = delete;
  SunkenPcg& operator=(const SunkenPcg&) = delete;
  // Takes H's coefficients from p (after linearise_shading) and the ADMM penalty rho.
  void linearise(const SunkenProblem& p, double rho);
  // `steps` iterations on H h = rhs from h.
  void solve(const Field& rhs, Field& h, int steps);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace basso::detail
