// The multi-tool dry run: each operation carves with its own tool (a rough with a 6 mm flat, then
// a finish with a 3 mm ball), exactly as carving the operations one after another with their
// bits; G-code read back at its tool changes (LinuxCNC T<n> M6, basso's GRBL comment + M0)
// carves the same; and a cancelled token stops the dry run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/simulate/dry_run_output.h"
#include "basso/cam/tool_library.h"

namespace basso::cam {
namespace {

Tool library_tool(const std::string& name) {
  auto library = load_tool_library(BASSO_SOURCE_DIR "/config/tools.json");
  EXPECT_TRUE(library) << library.error().to_string();
  const Tool* t = library ? library->find(name) : nullptr;
  EXPECT_NE(t, nullptr) << name;
  return t ? *t : Tool{};
}

Move mv(MoveKind kind, double x, double y, double z, double feed = 800) {
  Move m{kind, {x, y, z}};
  m.feed_mm_per_min = kind == MoveKind::rapid ? 0.0 : feed;
  return m;
}

// A 20 x 20 mm job: a zig-zag rough at Z -1 with flat6 (T1), then a wavy finish with ball3 (T2)
// that goes deeper than the rough in places and is sloped along most of its moves.
Toolpath two_tool_job(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> depth(-2.2, -0.4);
  Toolpath tp;
  Operation rough{"rough", library_tool("flat6"), 1, 18000, true, {}};
  rough.moves.push_back(mv(MoveKind::rapid, 2, 2, 5));
  rough.moves.push_back(mv(MoveKind::feed, 2, 2, -1, 300));
  for (int i = 0; i < 6; ++i) {
    const double y = 2 + 3.2 * i;
    rough.moves.push_back(mv(MoveKind::feed, i % 2 ? 2 : 18, y, -1));
    if (i < 5) rough.moves.push_back(mv(MoveKind::feed, i % 2 ? 2 : 18, y + 3.2, -1));
  }
  rough.moves.push_back(mv(MoveKind::rapid, rough.moves.back().end.x, rough.moves.back().end.y, 5));
  Operation finish{"finish raster-x", library_tool("ball3"), 2, 20000, true, {}};
  finish.moves.push_back(mv(MoveKind::rapid, 1, 1, 5));
  finish.moves.push_back(mv(MoveKind::feed, 1, 1, -1.2, 300));
  for (int row = 0; row < 12; ++row) {
    const double y = 1 + 1.6 * row;
    for (int k = 1; k <= 6; ++k) {
      const double x = row % 2 ? 19 - 3 * k : 1 + 3 * k;
      finish.moves.push_back(mv(MoveKind::feed, x, y, k == 6 && row < 11 ? -1.0 : depth(rng)));
    }
    if (row < 11)
      finish.moves.push_back(mv(MoveKind::feed, finish.moves.back().end.x, y + 1.6, -1.0));
  }
  finish.moves.push_back(
      mv(MoveKind::rapid, finish.moves.back().end.x, finish.moves.back().end.y, 5));
  tp.operations = {rough, finish};
  return tp;
}

DryRunOptions job_stock(int threads = 2) {
  DryRunOptions o;
  o.stock.size_x_mm = 20;
  o.stock.size_y_mm = 20;
  o.stock.thickness_mm = 6;
  o.stock.pitch_mm = 0.25;
  o.threads = threads;
  return o;
}

Toolpath only(const Operation& op) {
  Toolpath tp;
  tp.operations = {op};
  return tp;
}

// Samples (of equal grids) that differ by more than `by_mm`.
std::size_t samples_differing(const Heightfield& a, const Heightfield& b, double by_mm) {
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (std::abs(a.heights[i] - b.heights[i]) > by_mm) ++n;
  return n;
}

TEST(DryRunTools, TwoToolJobEqualsEachOperationCarvedInTurnWithItsTool) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Toolpath tp = two_tool_job(seed);
    const DryRunOptions options = job_stock();
    auto both = dry_run(tp, options);
    ASSERT_TRUE(both) << both.error().to_string();
    // The rough alone with flat6, then the finish alone with ball3 from where the rough ended:
    // carving only ever lowers a sample, so the two in turn leave the lower of the two Z-maps.
    auto rough = dry_run(only(tp.operations[0]), tp.operations[0].tool, options);
    DryRunOptions after_rough = options;
    after_rough.start = tp.operations[0].moves.back().end;
    auto finish = dry_run(only(tp.operations[1]), tp.operations[1].tool, after_rough);
    ASSERT_TRUE(rough && finish);
    const Heightfield& s = both->stock;
    ASSERT_EQ(s.size(), rough->stock.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      ASSERT_EQ(s.heights[i], std::min(rough->stock.heights[i], finish->stock.heights[i]))
          << "sample " << i;
    // And against brute force: every sample lowered by every straight move in program order,
    // each with its own operation's tool (dry_run.h's swept envelope, evaluated directly).
    for (int row = 0; row < s.rows; row += 2)
      for (int col = 0; col < s.cols; col += 2) {
        double low = 0.0;
        Point3 p = options.start;
        for (const Operation& op : tp.operations)
          for (const Move& m : op.moves) {
            low = std::min(low, swept_cutter_height(op.tool, p, m.end, s.x_mm(col), s.y_mm(row)));
            p = m.end;
          }
        low = std::max(low, -options.stock.thickness_mm);
        ASSERT_NEAR(s.at(row, col), low, 1e-5) << "row " << row << " col " << col;
      }
    // Both tools left their mark, and the report says which tool carved which operation.
    EXPECT_GT(samples_differing(s, finish->stock, 0.05), 100u)
        << "the rough cleared where the finish never went";
    EXPECT_GT(samples_differing(s, rough->stock, 0.05), 100u) << "the finish went below the rough";
    ASSERT_EQ(both->operations.size(), 2u);
    EXPECT_EQ(both->operations[0].tool, "flat6");
    EXPECT_EQ(both->operations[0].tool_number, 1);
    EXPECT_EQ(both->operations[0].moves, tp.operations[0].moves.size());
    EXPECT_EQ(both->operations[1].tool, "ball3");
    EXPECT_EQ(both->operations[1].name, "finish raster-x");
    EXPECT_EQ(both->moves, tp.move_count());
  }
}

TEST(DryRunTools, PerToolCarveDiffersFromEverySingleToolCarve) {
  const Toolpath tp = two_tool_job(7);
  auto both = dry_run(tp, job_stock());
  ASSERT_TRUE(both);
  for (const char* name : {"flat6", "ball3"}) {
    auto single = dry_run(tp, library_tool(name), job_stock());
    ASSERT_TRUE(single);
    EXPECT_GT(samples_differing(both->stock, single->stock, 0.05), 200u) << name;
    EXPECT_NE(both->removed_volume_mm3, single->removed_volume_mm3) << name;
    for (const auto& op : single->operations) EXPECT_EQ(op.tool, name);
  }
  // A flat6 rough removes more than ball3 could along the same moves: the per-tool volume lies
  // between the ball-only and the flat-only volumes.
  auto ball_only = dry_run(tp, library_tool("ball3"), job_stock());
  auto flat_only = dry_run(tp, library_tool("flat6"), job_stock());
  ASSERT_TRUE(ball_only && flat_only);
  EXPECT_GT(both->removed_volume_mm3, ball_only->removed_volume_mm3);
  EXPECT_LT(both->removed_volume_mm3, flat_only->removed_volume_mm3);
}

TEST(DryRunTools, ThreadCountDoesNotChangeAMultiToolCarve) {
  const Toolpath tp = two_tool_job(4);
  auto one = dry_run(tp, job_stock(1));
  auto three = dry_run(tp, job_stock(3));
  ASSERT_TRUE(one && three);
  EXPECT_EQ(one->stock, three->stock);
}

TEST(DryRunTools, ABadToolNamesItsOperation) {
  Toolpath tp = two_tool_job(1);
  tp.operations[1].tool.diameter_mm = -3;
  auto r = dry_run(tp, job_stock());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(r.error().message.find("operations[1] ('finish raster-x')"), std::string::npos)
      << r.error().to_string();
  EXPECT_NE(r.error().field.find("diameter_mm"), std::string::npos) << r.error().field;
}

TEST(DryRunTools, JsonReportListsTheOperationsWithTheirTools) {
  auto r = dry_run(two_tool_job(1), job_stock());
  ASSERT_TRUE(r);
  const std::string json = dry_run_report_json(*r);
  EXPECT_NE(json.find("\"tool\": \"flat6\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"tool\": \"ball3\""), std::string::npos);
  EXPECT_NE(json.find("\"tool_number\": 2"), std::string::npos);
}

// Written as G-code and read back, the program splits at its tool change in both dialects; with
// the tools given by T number it carves as the IR does, up to the writer's rounding (3 decimals
// in GRBL, 4 in LinuxCNC; Z rounds up).
TEST(DryRunTools, GcodeReadBackAtToolChangesCarvesLikeTheIr) {
  const Toolpath tp = two_tool_job(5);
  auto ir = dry_run(tp, job_stock());
  ASSERT_TRUE(ir);
  for (GcodeDialect dialect : {GcodeDialect::grbl, GcodeDialect::linuxcnc}) {
    SCOPED_TRACE(std::string(to_string(dialect)));
    GcodeOptions g;
    g.dialect = dialect;
    auto text = write_gcode(tp, g);
    ASSERT_TRUE(text) << text.error().to_string();
    ReaderOptions reader;
    reader.dialect = dialect == GcodeDialect::grbl ? GcodeDialect::grbl : GcodeDialect::linuxcnc;
    auto back = read_gcode(*text, reader);
    ASSERT_TRUE(back) << back.error().to_string();
    std::vector<int> numbers;
    for (auto& op : back->operations) {
      if (op.moves.empty()) continue;
      numbers.push_back(op.tool_number);
      op.tool = op.tool_number == 1 ? library_tool("flat6") : library_tool("ball3");
    }
    // Spindle changes also start operations; the tool numbers change once, 1 then 2.
    ASSERT_FALSE(numbers.empty());
    EXPECT_EQ(numbers.front(), 1);
    EXPECT_EQ(numbers.back(), 2);
    EXPECT_TRUE(std::is_sorted(numbers.begin(), numbers.end()));
    auto carved = dry_run(*back, job_stock());
    ASSERT_TRUE(carved) << carved.error().to_string();
    EXPECT_EQ(samples_differing(carved->stock, ir->stock, 0.01), 0u);
  }
}

TEST(DryRunCancel, ACancelledTokenStopsTheDryRun) {
  // A long program (over the poll interval) on one thread and on two.
  Toolpath tp = two_tool_job(2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(0, 20), z(-2, 0.5);
  for (int i = 0; i < 6000; ++i)
    tp.operations[1].moves.push_back(mv(MoveKind::feed, pos(rng), pos(rng), z(rng)));
  for (int threads : {1, 2}) {
    DryRunOptions options = job_stock(threads);
    const CancelToken holder = options.cancel;  // the caller's copy
    auto fine = dry_run(tp, options);
    ASSERT_TRUE(fine) << fine.error().to_string();
    holder.cancel();
    auto stopped = dry_run(tp, options);
    ASSERT_FALSE(stopped);
    EXPECT_EQ(stopped.error().code, ErrorCode::cancelled);
    auto single = dry_run(tp, library_tool("ball3"), options);
    ASSERT_FALSE(single);
    EXPECT_EQ(single.error().code, ErrorCode::cancelled);
  }
}

}  // namespace
}  // namespace basso::cam
