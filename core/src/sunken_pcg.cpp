// The smooth sunken relief's h-update (sunken_terms.h, pcg): preconditioned conjugate gradients on
// the linearised quadratic H h = rhs, in float, with the Hessian as three fused stencil passes and
// every pass split in row bands over the worker threads. H, the Hessian of the linearised energy:
//   H v = (ρ + 2c_h F) v + Dxᵀ Kx Dx v + Dyᵀ Ky Dy v + Bᵀ Dᵀ Ẽ D B v,
//   Kx = 2(c_d ex + c_w wx), Ẽ = 2 c_L ex (resp. y), B v = bx Dx v + by Dy v, b = −inv_s·l,
// computed as y = B v (pass 1), t = Dᵀ Ẽ D y (pass 2), and
//   out = d v + Dxᵀ(Kx Dx v + bx t) + Dyᵀ(Ky Dy v + by t) (pass 3).
// The preconditioner is the DCT-diagonal c₀ + c₁μ + c₂μ² of −Δ's eigenvalues μ.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dct_poisson.h"
#include "dct_rows.h"
#include "parallel_rows.h"
#include "sunken_terms.h"

namespace basso::detail {
namespace {

using Floats = std::vector<float>;

struct Operator {
  int rows = 0, cols = 0, workers = 1;
  Floats d, kx, ky, lx, ly, bx, by;  // per sample (x: edge to the right, y: edge above)
  mutable Floats y, t;               // pass buffers
  std::size_t size() const { return static_cast<std::size_t>(rows) * cols; }

  template <class Body>
  void bands(Body&& body) const {
    parallel_rows(rows, workers, [&](int r0, int r1, int) { body(r0, r1); });
  }

  void apply(const Floats& v, Floats& out) const {
    const int w = cols;
    bands([&](int r0, int r1) {  // pass 1: y = B v
      for (int r = r0; r < r1; ++r)
        for (int c = 0; c < w; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * w + c;
          const float dx = c + 1 < w ? v[i + 1] - v[i] : 0.0f;
          const float dy = r + 1 < rows ? v[i + w] - v[i] : 0.0f;
          y[i] = bx[i] * dx + by[i] * dy;
        }
    });
    bands([&](int r0, int r1) {  // pass 2: t = Dᵀ Ẽ D y
      for (int r = r0; r < r1; ++r)
        for (int c = 0; c < w; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * w + c;
          float s = 0;
          if (c + 1 < w) s -= lx[i] * (y[i + 1] - y[i]);
          if (c > 0) s += lx[i - 1] * (y[i] - y[i - 1]);
          if (r + 1 < rows) s -= ly[i] * (y[i + w] - y[i]);
          if (r > 0) s += ly[i - w] * (y[i] - y[i - w]);
          t[i] = s;
        }
    });
    auto gx = [&](std::size_t i) { return kx[i] * (v[i + 1] - v[i]) + bx[i] * t[i]; };
    auto gy = [&](std::size_t i) { return ky[i] * (v[i + w] - v[i]) + by[i] * t[i]; };
    bands([&](int r0, int r1) {  // pass 3
      for (int r = r0; r < r1; ++r)
        for (int c = 0; c < w; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * w + c;
          float s = d[i] * v[i];
          if (c + 1 < w) s -= gx(i);
          if (c > 0) s += gx(i - 1);
          if (r + 1 < rows) s -= gy(i);
          if (r > 0) s += gy(i - w);
          out[i] = s;
        }
    });
  }
};

void fill_operator(Operator& op, const SunkenProblem& p, double rho) {
  const std::size_t n = p.size();
  const double shade = p.c_l > 0 ? 2 * p.c_l : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    op.d[i] = static_cast<float>(rho + 2 * p.c_h * p.figure[i]);
    op.kx[i] = static_cast<float>(2 * (p.c_d * p.ex[i] + p.c_w * p.wx[i]));
    op.ky[i] = static_cast<float>(2 * (p.c_d * p.ey[i] + p.c_w * p.wy[i]));
    op.lx[i] = static_cast<float>(shade * p.ex[i]);
    op.ly[i] = static_cast<float>(shade * p.ey[i]);
    op.bx[i] = p.c_l > 0 ? static_cast<float>(-p.inv_s[i] * p.lx) : 0.0f;
    op.by[i] = p.c_l > 0 ? static_cast<float>(-p.inv_s[i] * p.ly) : 0.0f;
  }
}

// 1 / (rows·cols·P̂) per DCT coefficient, in the transposed (l, k) layout of precondition():
// P̂ = c0 + c1 μ + c2 μ², μ = μ_row(k) + μ_col(l) the eigenvalues of −Δ.
void preconditioner_diagonal(int rows, int cols, double c0, double c1, double c2, Floats& d) {
  std::vector<double> mu_r(static_cast<std::size_t>(rows)), mu_c(static_cast<std::size_t>(cols));
  for (int k = 0; k < rows; ++k)
    mu_r[static_cast<std::size_t>(k)] = 2 - 2 * std::cos(std::numbers::pi * k / rows);
  for (int l = 0; l < cols; ++l)
    mu_c[static_cast<std::size_t>(l)] = 2 - 2 * std::cos(std::numbers::pi * l / cols);
  const double scale = 1.0 / (static_cast<double>(rows) * cols);
  for (int l = 0; l < cols; ++l)
    for (int k = 0; k < rows; ++k) {
      const double mu = mu_c[static_cast<std::size_t>(l)] + mu_r[static_cast<std::size_t>(k)];
      d[static_cast<std::size_t>(l) * rows + k] =
          static_cast<float>(scale / (c0 + c1 * mu + c2 * mu * mu));
    }
}

// The smallest m >= n of the form 2^a 3^b 5^c 7^d: FFTW is fast there (a prime length such as a
// 809-pixel drawing costs it several times more).
int smooth_length(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int k = m;
    for (int f : {2, 3, 5, 7})
      while (k % f == 0) k /= f;
    if (k == 1) return m;
  }
}

// P⁻¹ applied on a grid padded with zeros to FFT-friendly sizes R × C and cropped back:
// Sᵀ P_RC⁻¹ S with S the zero extension is symmetric positive definite like P_RC⁻¹, so it is a
// valid CG preconditioner for any grid size.
struct Preconditioner {
  int rows, cols, workers, R, C;
  Floats diag;  // R × C, transposed layout
  mutable Scratch pad, t;
  Preconditioner(int r, int c, int w)
      : rows(r),
        cols(c),
        workers(w),
        R(smooth_length(r)),
        C(smooth_length(c)),
        diag(static_cast<std::size_t>(R) * static_cast<std::size_t>(C)),
        pad(static_cast<std::size_t>(R) * static_cast<std::size_t>(C)),
        t(static_cast<std::size_t>(R) * static_cast<std::size_t>(C)) {
    std::fill(pad.data(), pad.data() + pad.size(), 0.0f);
  }
  // z = P⁻¹ r; z may not alias r.
  void apply(const Floats& r, Floats& z) const {
    for (int i = 0; i < rows; ++i)
      std::copy_n(r.data() + static_cast<std::size_t>(i) * cols, cols,
                  pad.data() + static_cast<std::size_t>(i) * C);
    dct2_rows(pad.data(), t.data(), R, C, true, workers);  // t[l][r]
    dct2_rows(t.data(), t.data(), C, R, false, workers);   // t[l][k]
    for (std::size_t i = 0; i < diag.size(); ++i) t.data()[i] *= diag[i];
    dct3_rows(t.data(), pad.data(), C, R, true, workers);
    dct3_rows(pad.data(), pad.data(), R, C, false, workers);
    for (int i = 0; i < rows; ++i)
      std::copy_n(pad.data() + static_cast<std::size_t>(i) * C, cols,
                  z.data() + static_cast<std::size_t>(i) * cols);
    for (int i = 0; i < rows; ++i)  // the padding is zero again for the next call
      std::fill_n(pad.data() + static_cast<std::size_t>(i) * C + cols, C - cols, 0.0f);
    std::fill(pad.data() + static_cast<std::size_t>(rows) * C, pad.data() + pad.size(), 0.0f);
  }
};

double dot(const Floats& a, const Floats& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a[i]) * b[i];
  return s;
}

}  // namespace

struct SunkenPcg::State {
  Operator op;
  Preconditioner pre;
  Floats x, r, z, Ap, dir;
  State(int rows, int cols, int workers) : pre(rows, cols, workers) {
    op.rows = rows, op.cols = cols, op.workers = workers;
    const std::size_t n = op.size();
    for (Floats* f : {&op.d, &op.kx, &op.ky, &op.lx, &op.ly, &op.bx, &op.by, &op.y, &op.t, &x, &r,
                      &z, &Ap, &dir})
      f->resize(n);
  }
};

SunkenPcg::SunkenPcg(int rows, int cols, int threads)
    : state_(std::make_unique<State>(
          rows, cols,
          worker_count(threads, rows,
                       static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)))) {}

SunkenPcg::~SunkenPcg() = default;

void SunkenPcg::linearise(const SunkenProblem& p, double rho) {
  double mean_s2 = 0;
  for (double v : p.inv_s) mean_s2 += v * v;
  mean_s2 /= static_cast<double>(p.size());
  const double c1 = 2 * (p.c_d + p.c_w * 0.1);
  const double c2 = 2 * p.c_l * (p.lx * p.lx + p.ly * p.ly) * mean_s2 / 2;
  fill_operator(state_->op, p, rho);
  preconditioner_diagonal(state_->pre.R, state_->pre.C, rho + 2 * p.c_h, c1, c2, state_->pre.diag);
}

void SunkenPcg::solve(const Field& rhs, Field& h, int steps) {
  State& s = *state_;
  const std::size_t n = s.op.size();
  for (std::size_t i = 0; i < n; ++i) s.x[i] = static_cast<float>(h[i]);
  s.op.apply(s.x, s.Ap);
  for (std::size_t i = 0; i < n; ++i) s.r[i] = static_cast<float>(rhs[i] - s.Ap[i]);
  s.pre.apply(s.r, s.z);
  s.dir = s.z;
  double rz = dot(s.r, s.z);
  for (int it = 0; it < steps && rz > 0; ++it) {
    s.op.apply(s.dir, s.Ap);
    const double den = dot(s.dir, s.Ap);
    if (!(den > 0)) break;
    const float alpha = static_cast<float>(rz / den);
    for (std::size_t i = 0; i < n; ++i) s.x[i] += alpha * s.dir[i], s.r[i] -= alpha * s.Ap[i];
    if (it + 1 == steps) break;  // the last direction update would be unused
    s.pre.apply(s.r, s.z);
    const double rz_next = dot(s.r, s.z);
    const float beta = static_cast<float>(rz_next / rz);
    rz = rz_next;
    for (std::size_t i = 0; i < n; ++i) s.dir[i] = s.z[i] + beta * s.dir[i];
  }
  for (std::size_t i = 0; i < n; ++i) h[i] = s.x[i];
}

}  // namespace basso::detail
