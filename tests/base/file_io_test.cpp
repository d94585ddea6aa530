// file_io: read_whole_file's errors name the file and what went wrong before anything is read;
// write_durably from several threads at once onto one path (two GETs of an on-demand artifact)
// never shares a temporary: the file is always one writer's whole bytes and no temporary is left.
#include "basso/base/file_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/temp_dir.h"

namespace basso {
namespace {

namespace fs = std::filesystem;

TEST(ReadWholeFile, ReturnsTheBytesOfAFileEmptyOrNot) {
  test::TempDir dir;
  const std::string bytes = std::string("G0 X1\n\0binary\xff", 14);
  { std::ofstream(dir.path() / "a.nc", std::ios::binary) << bytes; }
  { std::ofstream(dir.path() / "empty.nc", std::ios::binary); }
  EXPECT_EQ(read_whole_file(dir.path() / "a.nc").value(), bytes);
  EXPECT_EQ(read_whole_file(dir.path() / "empty.nc").value(), "");
}

TEST(ReadWholeFile, NamesTheFileAndTheProblem) {
  test::TempDir dir;
  auto missing = read_whole_file(dir.path() / "nope.json", "tool library");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::file_not_found);
  EXPECT_EQ(missing.error().file, (dir.path() / "nope.json").string());
  EXPECT_EQ(missing.error().message, "tool library does not exist");

  auto directory = read_whole_file(dir.path(), "G-code file");
  ASSERT_FALSE(directory);
  EXPECT_EQ(directory.error().code, ErrorCode::file_unreadable);
  EXPECT_EQ(directory.error().message, "is a directory, not a G-code file");

  { std::ofstream(dir.path() / "big.nc") << std::string(1001, 'x'); }
  auto big = read_whole_file(dir.path() / "big.nc", "G-code file", 1000);
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().code, ErrorCode::too_large);
  EXPECT_EQ(big.error().message, "G-code file is 1001 bytes, over the limit of 1000 bytes");
  EXPECT_TRUE(read_whole_file(dir.path() / "big.nc", "G-code file", 1001));
}

TEST(WriteDurably, ConcurrentWritersOfOnePathEachLeaveAWholeFileAndNoTemporary) {
  test::TempDir dir;
  const fs::path target = dir.path() / "relief.stl";
  std::vector<std::thread> writers;
  writers.reserve(4);
  for (int w = 0; w < 4; ++w)
    writers.emplace_back([&, w] {
      const std::string bytes(200'000 + w, static_cast<char>('a' + w));
      for (int i = 0; i < 20; ++i) ASSERT_TRUE(write_durably(target, bytes));
    });
  for (auto& t : writers) t.join();
  const auto text = read_whole_file(target).value();
  ASSERT_GE(text.size(), 200'000u);
  const auto w = text.size() - 200'000;
  ASSERT_LT(w, 4u);
  EXPECT_EQ(text, std::string(text.size(), static_cast<char>('a' + w)));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"relief.stl"});
}

}  // namespace
}  // namespace basso
