#pragma once
// Bas relief from a picture or a depth map: the gradient-domain method of Wang 2011 ("3D digital
// relief generation", PhD thesis, Bournemouth University), chapter 3. docs/relief.md explains the
// method, its equations and what each option does to the result.
//
// Pipeline (make_bas_relief, mode = gradient or depth):
//   (optional bilateral pre-smoothing) → I as a height field (invert) → forward-difference
//   gradients G (eq. 3.1–3.2) → [depth mode: |G| > silhouette threshold set to 0, Weyrich et al.
//   2007] → attenuation G' = G·(α/|G|)(|G|/α)^β (Fattal et al. 2002; eq. 3.3–3.4) → unsharp
//   masking G'' = G' + λ(G' − blur_σ(G')) (eq. 3.5–3.6) → masked-out gradients 0 → Poisson
//   ∇²Ir = div G'' with Neumann boundaries, solved exactly by DCT (eq. 3.7) → map to [0, 1]
//   (robust percentiles with soft tails, or the thesis's min/max) → gamma (eq. 3.8) → scale to the
//   depth → [tool-aware: closing by the finishing tool's ball, so that all of it can be carved].
// wang2011_options() gives the thesis's own settings; the defaults are chosen from measurements on
// photographs (docs/relief.md, "Measured on photographs").
// mode = linear is the ArtCAM-style baseline: gray level linearly to height.
//
// Output convention (docs/architecture.md, "Heights"): z in [−depth_mm, 0], 0 = stock top = the
// relief's highest point, −depth_mm its deepest point. Masked-out (background) samples sit exactly
// at the base level −depth_mm: the relief stands up from a flat ground cut to the full depth.

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/core/gray_image.h"
#include "basso/core/heightfield.h"

namespace basso {

// How the reconstructed relief is mapped onto [0, 1] before gamma (step 6).
enum class DepthScaling {
  robust,  // the central samples (all but tail_percent at each end) span [m, 1 − m], the tails are
           // compressed softly into the outer m = 5 % (narrow edge spikes no longer set the scale)
  min_max,  // n = (Ir − min)/(max − min), the thesis (eq. 3.8): the extremes set the scale
};

enum class ReliefMode {
  gradient,  // the input is a picture; Wang 2011 ch. 3 gradient-domain pipeline
  linear,    // gray level → height, linearly (baseline; no gradient processing, no gamma)
  depth,     // the input is a depth map (bright = near = high); gradient pipeline plus silhouette
             // removal so that depth jumps at object boundaries do not eat the depth budget
};

struct BasReliefOptions {
  ReliefMode mode = ReliefMode::gradient;  // see ReliefMode; default gradient

  // Picture modes: false = bright is high; true = dark is high. Depth mode: false = bright is near
  // (high), true = dark is near. Default false.
  bool invert = false;

  // Attenuation threshold as a fraction of the mean gradient magnitude: α = alpha_ratio · mean|G|
  // over the part (eq. 3.3–3.4). Gradients stronger than α are compressed; weaker ones are kept
  // as they are (or boosted, with boost_weak_gradients — then α is only an overall scale, which
  // the depth scaling cancels). Unitless, default 1, range (0, ∞); the thesis uses 0.1.
  double alpha_ratio = 1.0;

  // Thesis attenuation (Fattal et al. 2002): gradients weaker than α are boosted by (α/|G|)^(1−β),
  // noise included. false: the factor is capped at 1 below α (a knee). Default false.
  bool boost_weak_gradients = false;

  // Attenuation exponent β of G' = G·(α/|G|)(|G|/α)^β (eq. 3.4). 1 = no attenuation, smaller =
  // stronger compression of large gradients. Unitless, default 0.9 (thesis), range (0, 1].
  double beta = 0.9;

  // Noise guard for the attenuation factor, which grows without bound as |G| → 0: gradients with
  // |G| below this are set to exactly 0 (treated as flat; quantisation noise is not amplified).
  // Gray levels (input in [0, 1]) per pixel. Default 1e-5 — below one 16-bit step (1/65535), so
  // every real 8- or 16-bit gray step survives. Range (0, ∞).
  double noise_threshold = 1e-5;

  // Standard deviation of the Gaussian of the unsharp mask (eq. 3.5), pixels. Larger σ boosts
  // coarser detail. Default 4 (measured on photographs; the thesis uses 2), range (0, 100].
  double sigma_px = 4.0;

  // Unsharp-mask strength λ of G'' = G' + λ(G' − blur(G')) (eq. 3.6). 0 = no sharpening.
  // Unitless, default 8 (measured; the thesis uses 5), range [0, ∞).
  double lambda = 8.0;

  // Gamma g of eq. 3.8 applied to the normalised relief n ∈ [0, 1]: h = n^(1/g). g > 1 lifts the
  // middle levels. Unitless, default 1 (measured; the thesis uses 2.5), range (0, ∞). Not used in
  // linear mode.
  double gamma = 1.0;

  // Base compression (after the Poisson solve, eq. 3.7): the relief's large-scale part — its heat-
  // kernel blur at σ = base_sigma_px — is kept at base_gain, the rest (the detail) in full:
  // Ir − (1 − g)·H_σ Ir. The depth then goes to the forms narrower than σ rather than to broad
  // light and shade. Gradient and depth modes. base_gain: unitless, default 1 = off (measured,
  // see docs/relief.md), range [0, 1]; base_sigma_px: pixels, default 32, range (0, 1000].
  double base_gain = 1.0;
  double base_sigma_px = 32.0;

  // Step 6 mapping (see DepthScaling). Default robust; min_max is the thesis.
  DepthScaling scaling = DepthScaling::robust;
  // robust: percentage of the part's samples in each tail (below the low / above the high
  // percentile), compressed softly. Percent, default 14 (measured), range (0, 25).
  double tail_percent = 14.0;

  // Gaussian pre-smoothing of the picture before the gradients, σ in pixels of the *picture*
  // (see picture_scale): removes JPEG block edges and sensor noise at the finest scale that the
  // unsharp mask would otherwise boost ninefold. Gradient mode only (a depth map's jumps must stay
  // one pixel wide for the silhouette test). 0 = off (thesis). Picture pixels, default 0.65
  // (measured on photographs, after edge_presmooth), range [0, 20].
  double presmooth_sigma_px = 0.65;

  // Grid samples per pixel of the original picture: the enlargement the caller's resampling
  // applied (relief_from_picture sets it from the grid; 1 = the image is the picture). JPEG blocks
  // and sensor noise live at the picture's own pixel pitch, so the Gaussian pre-smoothing runs at
  // σ = presmooth_sigma_px × max(1, picture_scale) grid samples; a shrunk picture (< 1) has been
  // area-averaged already and keeps σ in samples. Unitless, default 1, range (0, 1000].
  double picture_scale = 1.0;

  // Noise floor of the gradients as a multiple of the picture's measured noise σ (Immerkær 1996,
  // after pre-smoothing): G is scaled by |G|²/(|G|² + (k·σ)²), so gradients at the noise level
  // are halved and weaker ones fade out instead of being boosted. Gradient mode only. 0 = off
  // (thesis). Unitless,
  // default 0 (measured: no effect on photographs after pre-smoothing), range [0, 100].
  double noise_floor_factor = 0.0;

  // Tool-aware relief: the ball radius of the finishing tool, mm. > 0: the relief is closed by
  // that ball (no trench or hole narrower than the ball can reach) and rescaled to the depth,
  // repeatedly, so that the carved surface spans (nearly) all of depth_mm. 0 = off (default).
  // Range [0, 1000].
  double tool_radius_mm = 0.0;

  // Relief depth: the output spans z ∈ [−depth_mm, 0]. Millimetres, default 5, range (0, ∞).
  double depth_mm = 5.0;

  // Depth mode only: gradients with |G| above this are object silhouettes (depth jumps, Weyrich et
  // al. 2007) and are set to 0 before attenuation. Input depth units (the depth map scaled to
  // [0, 1]) per pixel; default 0.05 (a jump of 5 % of the whole depth range within one pixel),
  // range (0, ∞).
  double silhouette_threshold = 0.05;

  // Edge-preserving bilateral pre-smoothing of the input (for noisy photos), the full 2-D filter
  // over a disc. Default off.
  bool bilateral = false;
  // Gradient mode: the separable bilateral filter (Pham & van Vliet 2005; the same σs and σr as
  // below, 4× fewer taps) before the Gaussian pre-smoothing — it calms JPEG ringing and sensor
  // noise along strong edges without blurring the edges, so that less Gaussian pre-smoothing is
  // needed. Ignored when `bilateral` is set (the full filter runs instead). Default true
  // (measured on photographs, docs/relief.md); the thesis has none.
  bool edge_presmooth = true;
  // Bilateral spatial standard deviation, grid samples. Default 6 (measured on photographs: a
  // wider reach calms fur and print texture that JPEG disturbs, edges stay), range (0, 50].
  double bilateral_sigma_space_px = 6.0;
  // Bilateral range (gray-level) standard deviation, gray levels in [0, 1]. Default 0.1,
  // range (0, ∞).
  double bilateral_sigma_gray = 0.1;

  // Distance between samples of the output, mm (the caller has already resampled the picture to
  // it). Copied into Heightfield::pitch_mm. Default 0.1, range (0, ∞).
  double pitch_mm = 0.1;

  // Worker threads for the pipeline and the DCTs. 0 = one per hardware thread. Range [0, 256].
  int threads = 0;

  // Polled between the pipeline's steps and once per row inside them: once cancelled,
  // make_bas_relief returns ErrorCode::cancelled. Default: a token nobody cancels. (Equality
  // compares whether two option sets share one token.)
  CancelToken cancel;

  friend bool operator==(const BasReliefOptions&, const BasReliefOptions&) = default;
};

// The settings of Wang 2011 ch. 3 (min/max scaling, weak gradients boosted, α = 0.1 mean |G|,
// σ = 2 px, λ = 5, gamma 2.5, no pre-smoothing, no noise floor), `mode` and the other fields left
// at their defaults.
BasReliefOptions wang2011_options(ReliefMode mode = ReliefMode::gradient);

// The options back if every field is in range; otherwise invalid_argument with Error::field naming
// the first bad field (e.g. "sigma_px") and a message giving the value and the allowed range.
// NaN and infinities are always out of range.
Result<BasReliefOptions> validate(BasReliefOptions options);

// The relief of `image` (already resampled to options.pitch_mm per pixel). The result has the
// image's rows, cols and mask, pitch_mm = options.pitch_mm, origin (0, 0), and heights in
// [−depth_mm, 0]: the part's highest sample exactly at 0 and its lowest at −depth_mm, background
// samples exactly at −depth_mm. A flat part (constant image, or no gradient left) comes out flat
// at 0 — never NaN. Errors: invalid_argument for bad options (see validate) or an image whose
// size does not match rows × cols, is empty, or holds non-finite values; cancelled when
// options.cancel was cancelled before or during the work.
// Thread-safe: may be called from several threads at once.
Result<Heightfield> make_bas_relief(const GrayImage& image, const BasReliefOptions& options);

// Frees the picture-sized buffers make_bas_relief keeps on the calling thread for its next call
// (which then touches no fresh memory). A one-shot caller — `basso relief` — calls it before
// writing its files, so that they reuse those pages instead of faulting in new ones.
void release_relief_buffers();

}  // namespace basso
