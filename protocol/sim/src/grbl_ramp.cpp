// Velocity ramps of the simulated GRBL controller: the profiles grbl/stepper.c st_prep_buffer
// builds for a block (RAMP_ACCEL, RAMP_CRUISE, RAMP_DECEL, RAMP_DECEL_OVERRIDE and the forced
// deceleration of a feed hold), in closed form. See grbl_motion.h.
#include <algorithm>
#include <cmath>

#include "grbl_motion.h"

namespace basso::sim {

double Ramp::duration_s() const {
  double t = 0.0;
  for (int i = 0; i < count; ++i) t += phases[i].duration_s;
  return t;
}

double Ramp::distance_mm() const {
  double d = 0.0;
  for (int i = 0; i < count; ++i) {
    const Phase& p = phases[i];
    d += p.v0_mm_per_s * p.duration_s + 0.5 * p.accel_mm_per_s2 * p.duration_s * p.duration_s;
  }
  return d;
}

void Ramp::at(double t_s, double& distance_mm, double& speed_mm_per_s) const {
  distance_mm = 0.0;
  speed_mm_per_s = count > 0 ? phases[0].v0_mm_per_s : exit_mm_per_s;
  double t = std::max(0.0, t_s);
  for (int i = 0; i < count; ++i) {
    const Phase& p = phases[i];
    const double tau = std::min(t, p.duration_s);
    distance_mm += p.v0_mm_per_s * tau + 0.5 * p.accel_mm_per_s2 * tau * tau;
    speed_mm_per_s = std::max(0.0, p.v0_mm_per_s + p.accel_mm_per_s2 * tau);
    t -= tau;
    if (t <= 0.0) return;
  }
  speed_mm_per_s = exit_mm_per_s;
}

namespace {

struct Builder {
  Ramp ramp;
  double a;
  // A phase from speed v0 to v1 at acceleration ±a.
  void change(double v0, double v1) {
    const double duration = std::abs(v1 - v0) / a;
    if (duration > 0.0) ramp.phases[ramp.count++] = {duration, v0, v1 > v0 ? a : -a};
    ramp.exit_mm_per_s = v1;
  }
  void cruise(double v, double length_mm) {
    if (length_mm > 0.0 && v > 0.0) ramp.phases[ramp.count++] = {length_mm / v, v, 0.0};
    ramp.exit_mm_per_s = v;
  }
};

}  // namespace

Ramp plan_ramp(double v, double L, double n, double e, double a, bool hold) {
  v = std::max(0.0, v);
  L = std::max(0.0, L);
  Builder b{{}, a};
  const double inv_2a = 0.5 / a;
  // Decelerating over the whole block: the exit speed it reaches (RAMP_DECEL with an exit above
  // the plan, GRBL's "deceleration-only" override case).
  auto decel_through = [&] { b.change(v, std::sqrt(std::max(0.0, v * v - 2.0 * a * L))); };
  if (hold) {
    if (v * v * inv_2a <= L) {
      b.change(v, 0.0);
      b.ramp.stops_inside = true;
    } else {
      decel_through();
    }
    return b.ramp;
  }
  e = std::clamp(e, 0.0, n);
  if (v >= n) {  // cruising, or above a reduced nominal: down to n, cruise, down to e
    const double d1 = (v * v - n * n) * inv_2a, d3 = (n * n - e * e) * inv_2a;
    if (d1 + d3 >= L) {
      decel_through();
    } else {
      b.change(v, n);
      b.cruise(n, L - d1 - d3);
      b.change(n, e);
    }
    return b.ramp;
  }
  if (e >= v && (e * e - v * v) * inv_2a >= L) {  // acceleration only
    b.change(v, std::sqrt(v * v + 2.0 * a * L));
    return b.ramp;
  }
  if (e < v && (v * v - e * e) * inv_2a >= L) {  // deceleration only
    decel_through();
    return b.ramp;
  }
  const double d_accel = (n * n - v * v) * inv_2a, d_decel = (n * n - e * e) * inv_2a;
  if (d_accel + d_decel <= L) {  // trapezoid
    b.change(v, n);
    b.cruise(n, L - d_accel - d_decel);
    b.change(n, e);
  } else {  // triangle: the peak where the two ramps meet
    const double peak = std::sqrt(std::max(v * v, (2.0 * a * L + v * v + e * e) / 2.0));
    b.change(v, peak);
    b.change(peak, e);
  }
  return b.ramp;
}

}  // namespace basso::sim
