#pragma once
// Private to basso_cam: the exact gouge test of the moves of one raster pass, with a cheap exact
// proof first.
//
// A pass lies on a lattice line of the working field (y = that row's y) and its CL is known at
// every sample of the line. Along a lattice line the CL between two adjacent samples never exceeds
// the larger of theirs: each sample q contributes f(q) - h(|q - P|), which along the line peaks
// where P passes q's x, a lattice x, so on [x_k, x_k+1] it is monotone and at most its value at
// an end (h non-decreasing; with stock to leave, the offset profile h_s, which is <= h, so the CL
// map bounds the checker's f + s from above). A move on the line whose lowest height over every
// lattice interval it overlaps is at or above the larger CL of that interval's ends is therefore
// gouge-free by the swept criterion of gouge_check.h, up to the CL's float rounding (which
// kPassGougeTolMm covers). Only moves this does not prove go to GougeChecker's scan, so every
// answer is the scan's: the proof never accepts a move the scan rejects (pass_check_test.cpp).

#include <span>
#include <vector>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam::detail {

// Largest gouge (mm) a pass or link move may have: the CL values are float (about 2e-7 mm of
// rounding at a few mm depth), so the exact swept test is compared with this.
inline constexpr double kPassGougeTolMm = 3e-7;

// The CL along one working-field line: cl[k] at x = origin_x_mm + (first + k) * pitch_mm (as
// Heightfield::x_mm computes it), y = y_mm.
struct LineCl {
  std::span<const float> cl;
  int first = 0;
  double origin_x_mm = 0, pitch_mm = 1, y_mm = 0;

  // True when the move a -> b is proven gouge-free by the lattice bound above (both ends on the
  // line, within the samples' x range); false when it is not proven (it may still be clear).
  bool proves_clear(const Point3& a, const Point3& b) const;
};

// GougeChecker's tests for moves of one pass: first LineCl's proof, then the scan.
class PassCheck {
 public:
  PassCheck(const GougeChecker& check, const LineCl& line) : check_(&check), line_(line) {}

  // gouge_mm(a, b) <= kPassGougeTolMm.
  bool clear(const Point3& a, const Point3& b) const {
    return line_.proves_clear(a, b) || check_->gouge_mm(a, b) <= kPassGougeTolMm;
  }
  // gouge_between_clear_ends_mm(a, b) <= kPassGougeTolMm (a and b gouge-free positions).
  bool clear_between_clear_ends(const Point3& a, const Point3& b) const {
    return line_.proves_clear(a, b) || check_->clear_between_clear_ends(a, b, kPassGougeTolMm);
  }
  // gouge_from_clear_start_mm(a, b) <= kPassGougeTolMm (a a gouge-free position).
  bool clear_from_clear_start(const Point3& a, const Point3& b) const {
    return line_.proves_clear(a, b) || check_->gouge_from_clear_start_mm(a, b) <= kPassGougeTolMm;
  }
  // A move and its raised versions (same XY ends, heights at or above): the samples the move
  // gouges, then clear() / clear_between_clear_ends() of any raised version over those only
  // (GougeChecker::gouging_samples): the same answers, for the cost of one scan.
  std::vector<FieldSample> gouging(const Point3& a, const Point3& b) const {
    return check_->gouging_samples(a, b);
  }
  bool raised_clear(const Point3& a, const Point3& b, bool clear_ends,
                    std::span<const FieldSample> gouging) const {
    return line_.proves_clear(a, b) ||
           check_->gouge_on_mm(a, b, clear_ends, gouging) <= kPassGougeTolMm;
  }
  // The scan's value (no proof): for callers that use how deep a move gouges.
  double gouge_mm(const Point3& a, const Point3& b) const { return check_->gouge_mm(a, b); }
  const Tool& tool() const { return check_->tool(); }

 private:
  const GougeChecker* check_;
  LineCl line_;
};

}  // namespace basso::cam::detail
