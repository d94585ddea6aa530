#pragma once
// Dry-run material removal: carve a stock Z-map with the tool along every move of a Toolpath and
// report what the program would do — removed volume, time, moves, rapids into material, deep
// plunges, moves outside the machine's travel, and, against a target relief, gouges and stock left.
//
// Method (docs/simulation.md): the stock is a Heightfield (0 = stock top, negative into the
// material, bottom at -thickness). Arcs and helices become chords within chord_tolerance_mm.
// Every straight segment P(s) = P0 + s u (s in [0, l] along its XY projection, slope m = dz/ds)
// lowers each grid sample q within the tool radius R of the segment's XY projection to
//     min over s of  z(s) + h(|q - P(s)|)
// — the swept envelope of the cutter, not only its tip positions. With w = s - a (a = q's
// position along the segment, p its distance across it) this is z0 + m a + min_w g(w),
// g(w) = m w + h(sqrt(w^2 + p^2)), which is convex for convex profiles (every Tool kind), so its
// minimum over the feasible interval is the unconstrained minimiser clamped to it. The minimiser
// is closed-form for flat, ball and V tools and for horizontal moves of any tool; bull and
// tapered-ball tools on sloped moves use golden-section search to 1e-9 mm. The result is exact
// for the sampled grid up to floating point (tests compare it with dense brute force).
//
// Samples are processed in row bands on several threads; each band applies the moves in program
// order, so rapids-into-material and plunge checks see the stock as it is at that move.
//
// Tools: each operation's moves are swept with that operation's Tool (a rough with a 6 mm flat
// then a finish with a 3 mm ball carve as the two bits would), unless the caller names one tool
// for the whole program. A segment belongs to the operation of its move; the move from the last
// point of one operation to the first of the next uses the next operation's tool.

#include <optional>
#include <string>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/cam/tool.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

struct StockOptions {
  double size_x_mm = 100.0;    // stock width along X, mm, > 0
  double size_y_mm = 100.0;    // stock depth along Y, mm, > 0
  double thickness_mm = 20.0;  // stock thickness, mm, > 0; nothing is cut below -thickness
  double pitch_mm = 0.1;       // Z-map sample spacing, mm, > 0 (default 0.1, or the target's)
  double origin_x_mm = 0.0;    // program X of the stock's first sample column, mm
  double origin_y_mm = 0.0;    // program Y of the stock's first sample row, mm
  double top_z_mm = 0.0;       // program Z of the stock top, mm (basso writes Z 0 = top)
};

struct DryRunOptions {
  StockOptions stock;
  // When a target is given and use_target_grid is true, the stock takes the target's grid
  // (rows, cols, pitch, origin) and only thickness/top come from `stock`.
  bool use_target_grid = true;
  double chord_tolerance_mm = 0.005;  // arcs -> chords, max deviation, mm, > 0
  double tolerance_mm = 0.05;         // "on target" band for the comparison, mm, >= 0
  double plunge_limit_mm =
      1.0;  // feed plunges deeper than this below the stock surface warn, mm, > 0
  double rapid_clearance_mm =
      0.0;  // a rapid whose cutter comes closer than this to (or into) material warns, mm, >= 0
  bool check_travel = false;  // check moves against [travel_min_mm, travel_max_mm]
  Point3 travel_min_mm{};     // machine travel in program coordinates, mm
  Point3 travel_max_mm{};
  MachineProfile machine;          // for the run-time estimate (default: GRBL defaults)
  Point3 start{};                  // tool position before the first move (program coordinates)
  int threads = 0;                 // 0 = all hardware threads
  std::size_t max_warnings = 200;  // warnings listed per kind (all are counted)
  // Polled every few thousand segments in every band; once cancelled the dry run returns
  // ErrorCode::cancelled (never a partial report). Default: a token nobody cancels.
  CancelToken cancel;
};

enum class WarningKind {
  rapid_into_material,  // a G0/G28 whose cutter passes through stock (crash risk)
  deep_plunge,     // a feed move going down steeper than 45 deg, ending deeper than plunge_limit_mm
                   // into the stock
  outside_travel,  // a move leaves the machine's travel
};
std::string_view to_string(WarningKind kind);

struct DryRunWarning {
  WarningKind kind = WarningKind::rapid_into_material;
  int source_line = 0;    // Move::source_line
  double depth_mm = 0.0;  // how deep into material (rapid/plunge) or how far outside travel
  Point3 at{};            // where (a segment end point), program mm
  std::string message;
};

struct TargetComparison {
  double max_gouge_mm = 0.0;      // deepest point below the target (>= 0)
  Point3 max_gouge_at{};          // where, program mm (z = carved height)
  double residual_mean_mm = 0.0;  // stock left above the target, mean over all samples (>= 0 parts)
  double residual_p95_mm = 0.0;   // its 95th percentile
  double residual_max_mm = 0.0;   // its maximum
  double within_tolerance_share = 0.0;  // samples with |carved - target| <= tolerance, fraction
  double tolerance_mm = 0.0;
  std::size_t samples = 0;
};

// One operation as the dry run carved it.
struct DryRunOperation {
  std::string name;       // Operation::name
  int tool_number = 1;    // Operation::tool_number
  std::string tool;       // name of the tool that carved it
  std::size_t moves = 0;  // its moves
};

struct DryRunReport {
  std::vector<DryRunOperation> operations;  // in program order, with the tool each one used
  Heightfield stock;                // the carved Z-map (0 = stock top, heights relative to top_z)
  double removed_volume_mm3 = 0.0;  // sum over samples of depth removed * pitch^2
  std::size_t moves = 0, rapid_moves = 0, feed_moves = 0, arc_moves = 0, segments = 0;
  double cutting_length_mm = 0.0, rapid_length_mm = 0.0;
  RunTimeEstimate time;                 // planned and feed-only time (options.machine)
  std::vector<DryRunWarning> warnings;  // up to max_warnings per kind, in program order
  std::size_t rapid_into_material_count = 0, deep_plunge_count = 0, outside_travel_count = 0;
  std::optional<TargetComparison> target;
};

// Simulates the whole toolpath, each operation with its own Operation::tool. Errors:
// invalid_argument for bad options or a bad tool (field named, "operations[1].tool.diameter_mm"),
// too_large for a stock over 400 M samples, cancelled when options.cancel was cancelled.
Result<DryRunReport> dry_run(const Toolpath& toolpath, const DryRunOptions& options = {},
                             const Heightfield* target = nullptr);

// As above with one tool for every operation (Operation::tool is ignored): for a program whose
// tools are not known, or to ask "what would this bit alone do". Same errors.
Result<DryRunReport> dry_run(const Toolpath& toolpath, const Tool& tool,
                             const DryRunOptions& options = {},
                             const Heightfield* target = nullptr);

// Carved vs target; the target is sampled bilinearly at the carved grid's samples (identity when
// the grids agree); samples outside the target are skipped.
Result<TargetComparison> compare_to_target(const Heightfield& carved, const Heightfield& target,
                                           double tolerance_mm);

// The lowest point of the cutter swept along one straight segment, at XY point q (program mm),
// or +infinity when q is farther than the radius from the segment. The kernel of dry_run,
// exposed for tests and benchmarks.
double swept_cutter_height(const Tool& tool, const Point3& p0, const Point3& p1, double qx,
                           double qy);

}  // namespace basso::cam
