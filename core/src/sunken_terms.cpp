// The smooth sunken relief's operators and energies (sunken_terms.h); the PCG is sunken_pcg.cpp.
#include "sunken_terms.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace basso::detail {

void forward_x(const SunkenProblem& p, const double* h, double* out) {
  for (int r = 0; r < p.rows; ++r) {
    const double* row = h + static_cast<std::size_t>(r) * p.cols;
    double* o = out + static_cast<std::size_t>(r) * p.cols;
    for (int c = 0; c + 1 < p.cols; ++c) o[c] = row[c + 1] - row[c];
    o[p.cols - 1] = 0;
  }
}

void forward_y(const SunkenProblem& p, const double* h, double* out) {
  const std::size_t n = static_cast<std::size_t>(p.cols);
  for (int r = 0; r < p.rows; ++r)
    for (std::size_t c = 0; c < n; ++c)
      out[r * n + c] = r + 1 < p.rows ? h[(r + 1) * n + c] - h[r * n + c] : 0.0;
}

void adjoint_x_add(const SunkenProblem& p, const double* g, double* out) {
  for (int r = 0; r < p.rows; ++r) {
    const double* gr = g + static_cast<std::size_t>(r) * p.cols;
    double* o = out + static_cast<std::size_t>(r) * p.cols;
    for (int c = 0; c + 1 < p.cols; ++c) o[c + 1] += gr[c], o[c] -= gr[c];
  }
}

void adjoint_y_add(const SunkenProblem& p, const double* g, double* out) {
  const std::size_t n = static_cast<std::size_t>(p.cols);
  for (int r = 0; r + 1 < p.rows; ++r)
    for (std::size_t c = 0; c < n; ++c)
      out[(r + 1) * n + c] += g[r * n + c], out[r * n + c] -= g[r * n + c];
}

void linearise_shading(SunkenProblem& p, const Field& h) {
  Field gx(p.size()), gy(p.size());
  forward_x(p, h.data(), gx.data());
  forward_y(p, h.data(), gy.data());
  p.inv_s.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    p.inv_s[i] =
        1.0 / (p.pitch * std::sqrt(1.0 + (gx[i] * gx[i] + gy[i] * gy[i]) / (p.pitch * p.pitch)));
}

Field shading(const SunkenProblem& p, const Field& h) {
  Field gx(p.size()), gy(p.size()), out(p.size());
  forward_x(p, h.data(), gx.data());
  forward_y(p, h.data(), gy.data());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double px = gx[i] / p.pitch, py = gy[i] / p.pitch;
    out[i] = (p.lz - p.lx * px - p.ly * py) / std::sqrt(1.0 + px * px + py * py);
  }
  return out;
}

namespace {

// out += Bᵀ y.
void shade_adjoint_add(const SunkenProblem& p, const Field& y, Field& out, Field& tmp) {
  for (std::size_t i = 0; i < p.size(); ++i) tmp[i] = -p.inv_s[i] * p.lx * y[i];
  adjoint_x_add(p, tmp.data(), out.data());
  for (std::size_t i = 0; i < p.size(); ++i) tmp[i] = -p.inv_s[i] * p.ly * y[i];
  adjoint_y_add(p, tmp.data(), out.data());
}

double sq(double v) { return v * v; }

}  // namespace

SunkenEnergies energies(const SunkenProblem& p, const Field& h) {
  Field gx(p.size()), gy(p.size()), ix(p.size()), iy(p.size());
  forward_x(p, h.data(), gx.data());
  forward_y(p, h.data(), gy.data());
  const Field shade = shading(p, h);
  forward_x(p, shade.data(), ix.data());
  forward_y(p, shade.data(), iy.data());
  SunkenEnergies e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.depth += p.ex[i] * sq(gx[i] - p.depth_gx[i]) + p.ey[i] * sq(gy[i] - p.depth_gy[i]);
    e.shading += p.ex[i] * sq(ix[i] - p.shade_gx[i]) + p.ey[i] * sq(iy[i] - p.shade_gy[i]);
    e.line += p.wx[i] * sq(gx[i] - p.line_gx[i]) + p.wy[i] * sq(gy[i] - p.line_gy[i]);
    e.height += p.figure[i] ? h[i] * h[i] : 0.0;
  }
  // Each term normalised by its count (c_t = w_t / N_t).
  e.total = p.c_d * e.depth + p.c_l * e.shading + p.c_w * e.line + p.c_h * e.height;
  e.depth /= p.n_d, e.shading /= p.n_d, e.line /= p.n_w, e.height /= p.n_h;
  return e;
}

Field gradient_rhs(const SunkenProblem& p) {
  const std::size_t n = p.size();
  Field out(n, 0.0), tx(n), ty(n), a(n), ax(n), ay(n);
  for (std::size_t i = 0; i < n; ++i) {
    tx[i] = 2 * (p.c_d * p.ex[i] * p.depth_gx[i] + p.c_w * p.wx[i] * p.line_gx[i]);
    ty[i] = 2 * (p.c_d * p.ey[i] * p.depth_gy[i] + p.c_w * p.wy[i] * p.line_gy[i]);
  }
  adjoint_x_add(p, tx.data(), out.data());
  adjoint_y_add(p, ty.data(), out.data());
  if (p.c_l <= 0) return out;
  // b_L = E (∇I* − D a), a = lz·inv_s·pitch; contributes Bᵀ Dᵀ (2 c_L b_L).
  for (std::size_t i = 0; i < n; ++i) a[i] = p.lz * p.inv_s[i] * p.pitch;
  forward_x(p, a.data(), ax.data());
  forward_y(p, a.data(), ay.data());
  Field y(n, 0.0), tmp(n);
  for (std::size_t i = 0; i < n; ++i) {
    tx[i] = 2 * p.c_l * p.ex[i] * (p.shade_gx[i] - ax[i]);
    ty[i] = 2 * p.c_l * p.ey[i] * (p.shade_gy[i] - ay[i]);
  }
  adjoint_x_add(p, tx.data(), y.data());
  adjoint_y_add(p, ty.data(), y.data());
  shade_adjoint_add(p, y, out, tmp);
  return out;
}

}  // namespace basso::detail
