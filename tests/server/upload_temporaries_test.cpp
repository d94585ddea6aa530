// remove_stale_upload_temporaries (server/src/upload_temporaries.h): which files of uploads/ it
// removes at a daemon's start. The kill itself is tests/e2e/daemon_upload_kill_test.cpp.
#include "upload_temporaries.h"

#include <gtest/gtest.h>

#include "server/test_util.h"

namespace basso::server {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct UploadsDir {
  test::TempDir dir;
  fs::path uploads = dir.path() / "uploads";
  UploadsDir() { fs::create_directories(uploads); }
  fs::path put(const std::string& name, std::chrono::minutes age = 0min) const {
    const fs::path p = uploads / name;
    std::ofstream(p, std::ios::binary) << "G0 X1\n";
    fs::last_write_time(p, fs::file_time_type::clock::now() - age);
    return p;
  }
};

const char* const finished = "0123456789abcdef0123456789abcdef.nc";
const char* const temporary = "0123456789abcdef0123456789abcdef.part-00ff00ff00ff00ff-3.nc";

TEST(UploadTemporaries, SingleNodeStartRemovesEveryTemporaryAndNoUpload) {
  UploadsDir d;
  const auto kept = d.put(finished);
  const auto young = d.put(temporary);
  const auto png = d.put("fedcba9876543210fedcba9876543210.part-0000000000000001-0.png", 5min);
  EXPECT_EQ(remove_stale_upload_temporaries(d.uploads, 0s), 2);
  EXPECT_TRUE(fs::exists(kept));
  EXPECT_FALSE(fs::exists(young));
  EXPECT_FALSE(fs::exists(png));
}

// A shared data directory (PostgreSQL scale-out): another node may be writing a temporary now, so
// only ones older than the age are removed.
TEST(UploadTemporaries, SharedStoreStartKeepsTemporariesYoungerThanTheAge) {
  UploadsDir d;
  const auto young = d.put(temporary, 5min);
  const auto old = d.put("fedcba9876543210fedcba9876543210.part-0000000000000001-0.stl", 61min);
  const auto old_upload = d.put(finished, 24 * 60min);
  EXPECT_EQ(remove_stale_upload_temporaries(d.uploads, shared_store_temporary_age), 1);
  EXPECT_TRUE(fs::exists(young));
  EXPECT_FALSE(fs::exists(old));
  EXPECT_TRUE(fs::exists(old_upload));
}

TEST(UploadTemporaries, AMissingUploadsDirectoryRemovesNothing) {
  test::TempDir dir;
  EXPECT_EQ(remove_stale_upload_temporaries(dir.path() / "uploads", 0s), 0);
}

}  // namespace
}  // namespace basso::server
