// Issue 18 item 9: artifacts are complete or absent — written to a temporary, fsynced, renamed,
// the directory fsynced. What a test can see: the file complete, no temporary left, a reader never
// seeing part of a file while it is replaced, a failed write leaving the old file as it was.
#include "basso/base/file_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>

#include "basso/core/heightmap_io.h"
#include "support/temp_dir.h"

namespace basso {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(DurableFile, WritesTheWholeFileAndLeavesNoTemporary) {
  test::TempDir dir;
  const std::string bytes(3 << 20, 'x');
  ASSERT_TRUE(write_durably(dir.path() / "program.nc", bytes));
  EXPECT_EQ(read(dir.path() / "program.nc"), bytes);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"program.nc"});
  EXPECT_EQ(temp_path_for(dir.path() / "relief.png", "part-7"), dir.path() / "relief.part-7.png");
}

TEST(DurableFile, AReaderSeesTheOldFileOrTheNewOneNeverPartOfOne) {
  test::TempDir dir;
  const auto path = dir.path() / "report.json";
  const std::string a(1 << 20, 'a'), b(1 << 20, 'b');
  ASSERT_TRUE(write_durably(path, a));
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, torn{0};
  std::thread reader([&] {
    while (!done) {
      const std::string got = read(path);
      ++reads;
      if (got != a && got != b) ++torn;
    }
  });
  for (int i = 0; i < 40; ++i) ASSERT_TRUE(write_durably(path, i % 2 ? a : b));
  done = true;
  reader.join();
  EXPECT_GT(reads, 0);
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"report.json"});
}

TEST(DurableFile, AFailedWriterLeavesTheOldFileAndNoTemporary) {
  test::TempDir dir;
  const auto path = dir.path() / "carved.png";
  ASSERT_TRUE(write_durably(path, "old"));
  auto r = write_durably({path}, [](const std::vector<std::filesystem::path>& t) -> Result<void> {
    std::ofstream(t[0], std::ios::binary) << "half";
    return fail(ErrorCode::io_error, "disk full");
  });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "disk full");
  EXPECT_EQ(read(path), "old");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"carved.png"});
  // A writer that forgot a file: io_error naming the file (not its temporary), nothing renamed.
  auto missing = write_durably({dir.path() / "a.stl", dir.path() / "b.stl"},
                               [](const std::vector<std::filesystem::path>& t) -> Result<void> {
                                 std::ofstream(t[0]) << "only a";
                                 return {};
                               });
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::io_error);
  EXPECT_EQ(missing.error().file, (dir.path() / "b.stl").string()) << missing.error().to_string();
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"carved.png"});
  // A directory that does not exist.
  auto nodir = write_durably(dir.path() / "nope" / "x.nc", "x");
  ASSERT_FALSE(nodir);
  EXPECT_EQ(nodir.error().code, ErrorCode::io_error);
  EXPECT_NE(nodir.error().to_string().find("x.nc"), std::string::npos);
}

TEST(DurableFile, AHeightmapAndItsSidecarArriveTogether) {
  test::TempDir dir;
  Heightfield h(4, 5, 0.5);
  for (std::size_t i = 0; i < h.heights.size(); ++i) h.heights[i] = -0.1f * static_cast<float>(i);
  const auto png = dir.path() / "relief.png", sidecar = dir.path() / "relief.json";
  ASSERT_TRUE(write_durably({png, sidecar}, [&](const std::vector<std::filesystem::path>& t) {
    return save_heightmap(h, t[0].string());
  }));
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"relief.json", "relief.png"}));
  auto back = load_heightmap(png.string());
  ASSERT_TRUE(back) << back.error().to_string();
  EXPECT_EQ(back->rows, 4);
  EXPECT_NEAR(back->heights.back(), h.heights.back(), 1e-3);
}

}  // namespace
}  // namespace basso
