#pragma once
// Sunken reliefs (Wang 2011, thesis ch. 5): the figure carved BELOW a flat stock top, Egyptian
// style. Convention (docs/architecture.md): the background is exactly 0 (the stock top, uncut) and
// every sample is <= 0. Formulas and their equation numbers: docs/relief.md, "Sunken reliefs".
//
//  - Engraved lines (§5.4, eq. 5.6 in basso's sign convention): z = −d·L for a cleaned,
//    anti-aliased line image L ∈ [0, 1] (line_drawing.h). Background exactly 0, strokes at −d.
//  - Smooth sunken relief (§5.5): heights h minimising
//        E = w_d·E_d + w_L·E_L + w_w·E_w (+ w_h·E_h) (eqs. 5.13, 5.17, 5.20, 5.23)
//    subject to −h_max <= h <= 0 and h = 0 outside the figure (eq. 5.22), from a depth field with
//    its figure mask (a depth map, or a mesh's z-buffer) and a line image:
//        E_d = 1/N_d Σ_inside-edges |∇h − A(∇z)|²       depth term, A = Fattal attenuation
//              a(g) = (α/|g|)(|g|/α)^β, α = alpha·mean|∇z|; its normal equations are the
//              Laplacian equation Δh = div A(∇z) of eq. 5.13, scaled so the integrated figure
//              spans depth_range·h_max
//        E_L = 1/N_L Σ_inside-edges |∇I(h) − ∇I*|²    Lambertian shading gradients against the
//              model's rendering I* under the light; I(h) = n(h)·l with the normalisation
//              1/√(1 + |∇h|²) taken from the previous iterate (linearised, as the thesis does)
//        E_w = 1/N_w Σ_stroke-neighbourhood |∇h − ∇(−line_depth·L)|²  the lines cut in
//        E_h = 1/N_h Σ_inside h²                        optional depth penalty
//    Each outer step re-linearises the shading and solves the box-constrained quadratic by ADMM
//    (h-update by conjugate gradients preconditioned with the DCT-diagonalised
//    c₁(−Δ) + c₂Δ² + ρ — the Neumann Laplacian of poisson.h —, z-update the projection on the
//    box). The true (non-linearised) energy is evaluated after every outer step and logged; a step
//    that would raise it is halved (the box is convex, so the blend stays feasible) and, failing
//    that, dropped: the logged energies never increase.
//
// Heights live on the depth field's samples (pixel centres), not on pixel corners: with h on
// corners and 2×2 centred differences at the centres, the checkerboard mode has zero gradient
// everywhere and the system is singular in a way no preconditioner fixes.

#include <functional>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/core/gray_image.h"
#include "basso/core/heightfield.h"

namespace basso {

// Engraved-line sunken relief: z = −depth_mm·L on a grid of pitch_mm (rows, cols of `lines`),
// mask = the line image's mask (background samples at 0 too). Errors: invalid_argument for
// depth_mm or pitch_mm <= 0 (or not finite), an empty image, values outside [0, 1].
Result<Heightfield> engraved_line_relief(const GrayImage& lines, double depth_mm, double pitch_mm);

struct SunkenEnergies {
  double depth = 0.0, shading = 0.0, line = 0.0, height = 0.0;  // E_d, E_L, E_w, E_h (unweighted)
  double total = 0.0;                                           // the weighted sum E
};

struct SunkenReliefOptions {
  double depth_mm = 3.0;            // h_max: deepest cut, mm (> 0)
  double depth_range = 0.8;         // the figure's own relief spans this fraction of h_max, (0, 1]
  double line_depth = 0.3;          // engraved line depth as a fraction of h_max, [0, 1]
  double w_depth = 1.0;             // w_d (>= 0)
  double w_shading = 1.0;           // w_L (>= 0)
  double w_line = 1.0;              // w_w (>= 0)
  double w_height = 0.0;            // w_h, the optional E_h (>= 0)
  double alpha = 0.1;               // Fattal α as a fraction of the mean depth gradient (> 0)
  double beta = 0.9;                // Fattal β, (0, 1]
  double light_azimuth_deg = 315;   // shading light, clockwise from +y (the picture's top)
  double light_elevation_deg = 45;  // (0, 90]
  int line_radius_px = 2;           // stroke neighbourhood: L >= 0.5 dilated by this, pixels (>= 0)
  int outer_steps = 3;              // re-linearisations of the shading (>= 1)
  int admm_steps = 3;               // ADMM iterations per outer step (>= 1)
  int cg_steps = 4;                 // PCG iterations per ADMM h-update (>= 1)
  double rho = 0.0;                 // ADMM penalty; 0 = from the terms' scale
  int threads = 0;                  // DCT threads (0 = all)
  // Called after every outer step with its number (1-based) and the energies; may be empty.
  std::function<void(int, const SunkenEnergies&)> log;
  CancelToken cancel;  // polled per ADMM step: cancelled → ErrorCode::cancelled
};

Result<void> validate(const SunkenReliefOptions& options);

struct SunkenRelief {
  Heightfield relief;                    // the depth field's grid; mask = the figure
  std::vector<SunkenEnergies> energies;  // one per outer step, non-increasing in total
  SunkenEnergies initial;                // of the starting point (the integrated figure, top at 0)
};

// `depth`: the model's depth field, larger z = nearer the viewer, mm on its grid (pitch), with the
// figure as mask (required, at least one sample). `lines`: the line image on the same grid (same
// rows and cols; L in [0, 1]). Errors: invalid_argument for bad options, sizes or a missing /
// empty figure; cancelled.
Result<SunkenRelief> smooth_sunken_relief(const Heightfield& depth, const GrayImage& lines,
                                          const SunkenReliefOptions& options = {});

// Lambertian rendering of a field with the light above (n·l clamped at 0, normals from forward
// differences over the pitch), for tests and the shading term's target.
std::vector<float> lambert_shading(const Heightfield& field, double azimuth_deg,
                                   double elevation_deg);

}  // namespace basso
