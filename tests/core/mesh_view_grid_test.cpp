// Review finding D2: the mesh relief and the mesh line drawing fit their grid by one rule
// (core/src/view_grid.h), so a model's relief and its drawing from one view share their samples:
// same pitch, same fit scale, the drawing larger by its margin on every side.
#include <gtest/gtest.h>

#include <random>

#include "basso/core/mesh_lines.h"
#include "basso/core/mesh_relief.h"
#include "support/mesh_fixtures.h"

namespace basso {
namespace {

TEST(MeshViewGrid, ReliefAndDrawingShareTheGridOnRandomViewsAndSizes) {
  const Mesh model = test::torus(2.0, 0.7, 32, 16);
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> angle(-180, 180), size(5, 40), pitch(0.1, 0.6);
  for (int trial = 0; trial < 12; ++trial) {
    SCOPED_TRACE(trial);
    const Vec3d view{std::cos(angle(rng)), std::sin(angle(rng)), 0.5 + trial % 3};
    const bool by_width = trial % 2 == 0;
    const double mm = size(rng), p = pitch(rng);
    MeshReliefOptions ro;
    ro.view = view;
    ro.width_mm = by_width ? mm : 0;
    ro.height_mm = by_width ? 0 : mm;
    ro.pitch_mm = p;
    ro.lambda = 0;  // no smoothing: the relief sees the model itself, as the drawing does
    MeshLineOptions lo;
    lo.view = view;
    lo.width_mm = ro.width_mm;
    lo.height_mm = ro.height_mm;
    lo.pitch_mm = p;
    lo.margin_px = trial % 4;
    auto relief = make_mesh_relief(model, ro);
    auto drawing = mesh_line_drawing(model, lo);
    ASSERT_TRUE(relief) << relief.error().to_string();
    ASSERT_TRUE(drawing) << drawing.error().to_string();
    EXPECT_EQ(drawing->depth.rows, relief->field.rows + 2 * lo.margin_px);
    EXPECT_EQ(drawing->depth.cols, relief->field.cols + 2 * lo.margin_px);
    EXPECT_EQ(drawing->depth.pitch_mm, relief->field.pitch_mm);
    EXPECT_EQ(drawing->mm_per_unit, relief->mm_per_unit);
    // The fitted side is exactly the size asked for.
    const int fitted = by_width ? relief->field.cols : relief->field.rows;
    EXPECT_NEAR((fitted - 1) * relief->field.pitch_mm, mm, 1e-9 * mm);
  }
}

TEST(MeshViewGrid, EachCallerNamesItsGridInTheSizeLimit) {
  const Mesh model = test::icosphere(1);
  MeshReliefOptions ro;
  ro.max_megasamples = 0.001;
  MeshLineOptions lo;
  lo.max_megasamples = 0.001;
  auto relief = make_mesh_relief(model, ro);
  auto drawing = mesh_line_drawing(model, lo);
  ASSERT_FALSE(relief);
  ASSERT_FALSE(drawing);
  EXPECT_EQ(relief.error().code, ErrorCode::too_large);
  EXPECT_EQ(drawing.error().code, ErrorCode::too_large);
  EXPECT_NE(relief.error().message.find("the relief would have"), std::string::npos);
  EXPECT_NE(drawing.error().message.find("the drawing would have"), std::string::npos);
}

}  // namespace
}  // namespace basso
