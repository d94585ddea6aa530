#pragma once
// Private to the dry run: option checks and the cutters that carve each operation.

#include <cstdint>
#include <vector>

#include "basso/cam/simulate/dry_run.h"
#include "simulate/swept_cutter.h"

namespace basso::cam::detail {

// invalid_argument naming the option field ("stock.pitch_mm") for the first bad option.
Result<void> check_options(const DryRunOptions& options);

// The tools that carve: one per operation (or `override` for all), validated, as cutter shapes;
// op_shape[i] is operation i's index into tools/shapes. Equal tools share one shape. A bad tool
// is invalid_argument with validate()'s field ("tools[ball3].diameter_mm") and, per operation,
// the operation's index and name in the message. The pointers refer into the toolpath (or to
// `override`): they live as long as those.
struct Cutters {
  std::vector<const Tool*> tools;
  std::vector<CutterShape> shapes;
  std::vector<std::uint32_t> op_shape;
};
Result<Cutters> cutters_of(const Toolpath& toolpath, const Tool* override);

}  // namespace basso::cam::detail
