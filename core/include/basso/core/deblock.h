#pragma once
// Deblocking of JPEG-decoded pictures: JPEG codes 8 × 8 blocks on their own (ITU T.81 §A.2), and
// coarse quantisation leaves a step at each block boundary. The gradient relief turns such steps
// into a visible grid of ridges, so decode_gray_image smooths them out of JPEG pictures before
// anything else sees them (ImageLoadOptions::jpeg_deblock). docs/relief.md, "JPEG deblocking".
//
// The filter (ours, after the boundary filters of H.264 / ITU-T H.264 §8.7, simplified): across
// each block boundary, with p3 p2 p1 p0 | q0 q1 q2 q3 the samples on either side,
//   step  d = (q0 − p0) − (slope continuing from both sides) = (q0 − p0) − ((p0 − p1) + (q1 −
//   q0))/2 flat  both sides are smooth: max |p(i+1) − p(i)|, |q(i+1) − q(i)| over i < 3 ≤
//   flat_limit small |q0 − p0| ≤ step_limit (larger steps are edges of the picture, not of the
//   coding)
// where flat and small hold, d is spread as a ramp over the 8 samples: p_i += d·(7 − 2i)/16 and
// q_i −= d·(7 − 2i)/16 (i = 0..3), so the boundary step becomes d/8, the same as the slope of a
// ramp across the two blocks. Vertical boundaries first, then horizontal ones.

#include <span>

namespace basso {

struct DeblockOptions {
  // Largest step across a boundary that is smoothed, in the samples' units. Larger steps are
  // picture edges. Default 0 = nothing is changed; decode_gray_image derives it from the file's
  // quantisation (see jpeg_deblock_limits). Range [0, ∞).
  float step_limit = 0.0f;
  // Largest step between neighbours inside either block for that side to count as flat (where a
  // block edge shows most and nothing is lost by smoothing). Same units, default 0, range [0, ∞).
  float flat_limit = 0.0f;
};

// The limits for a JPEG whose luminance quantiser has DC step `dc_quantiser` (the DQT table's
// first entry, 1..255 for 8-bit JPEG): the mean of a block is coded in steps of dc_quantiser / 8
// gray levels, so block edges up to a few such steps are coding error. Samples in 0..255.
//   step_limit = 3 · dc_quantiser / 8,  flat_limit = dc_quantiser / 8.
DeblockOptions jpeg_deblock_limits(int dc_quantiser);

// Deblocks `samples` (interleaved, `channels` per pixel, width × height, row-major from the top
// row as stored in the JPEG, block grid starting at pixel (0, 0)) in place, each channel alone.
// A boundary with fewer than four samples on its far side (the picture ends within four samples
// of it) is left alone.
void deblock_8x8(std::span<float> samples, int width, int height, int channels,
                 const DeblockOptions& options);

}  // namespace basso
