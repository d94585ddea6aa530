// json_fields: every problem of an object at once, each with its field path and the same words
// in every layer; whole numbers checked against the target type's range; a FieldReader names its
// file and flags the keys it did not read.
#include "basso/base/json_fields.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace basso::json_fields {
namespace {

std::string listed(const std::vector<Error>& problems) {
  std::string out;
  for (const auto& p : problems) out += p.field + " " + p.message + "; ";
  return out;
}

TEST(JsonFields, ReadsPresentFieldsLeavesAbsentOnesAndListsEveryWrongType) {
  const Json j = Json::parse(R"({"d": 2.5, "s": "x", "b": true, "n": 7, "bad_d": "no",
      "bad_s": 1, "bad_b": 0, "bad_n": 1.5, "axes": [1, "y", 3]})");
  std::vector<Error> problems;
  double d = 0, absent = -1;
  std::string s;
  bool b = false;
  int n = 0;
  std::array<double, 3> axes{0, 0, 0};
  EXPECT_TRUE(read_number(j, "d", "sec", d, problems));
  EXPECT_FALSE(read_number(j, "none", "sec", absent, problems));
  EXPECT_TRUE(read_string(j, "s", "sec", s, problems));
  EXPECT_TRUE(read_bool(j, "b", "sec", b, problems));
  EXPECT_TRUE(read_int(j, "n", "sec", n, problems));
  EXPECT_EQ(d, 2.5);
  EXPECT_EQ(absent, -1);
  EXPECT_EQ(s, "x");
  EXPECT_TRUE(b);
  EXPECT_EQ(n, 7);
  EXPECT_TRUE(problems.empty());
  EXPECT_FALSE(read_number(j, "bad_d", "sec", d, problems));
  EXPECT_FALSE(read_string(j, "bad_s", "sec", s, problems));
  EXPECT_FALSE(read_bool(j, "bad_b", "sec", b, problems));
  EXPECT_FALSE(read_int(j, "bad_n", "sec", n, problems));
  EXPECT_FALSE(read_axes(j, "axes", "", axes, problems));
  EXPECT_EQ(listed(problems),
            "sec.bad_d must be a number; sec.bad_s must be a string; sec.bad_b must be true or "
            "false; sec.bad_n must be a whole number; axes[1] must be a number; ");
  EXPECT_EQ(axes, (std::array<double, 3>{1, 0, 3}));
  for (const auto& p : problems) EXPECT_EQ(p.code, ErrorCode::invalid_spec);
}

TEST(JsonFields, WholeNumbersMustFitTheirType) {
  const Json j = Json::parse(R"({"neg": -1, "big": 4294967296, "max": 18446744073709551615,
      "min": -9223372036854775808})");
  std::vector<Error> problems;
  unsigned u = 5;
  int i = 5;
  std::uint64_t u64 = 0;
  std::int64_t i64 = 0;
  EXPECT_FALSE(read_int(j, "neg", "", u, problems));
  EXPECT_FALSE(read_int(j, "big", "", i, problems));
  EXPECT_FALSE(read_int(j, "big", "", u, problems));
  EXPECT_TRUE(read_int(j, "max", "", u64, problems));
  EXPECT_TRUE(read_int(j, "min", "", i64, problems));
  EXPECT_TRUE(read_int(j, "neg", "", i, problems));
  EXPECT_EQ(u, 5u);
  EXPECT_EQ(u64, UINT64_MAX);
  EXPECT_EQ(i64, INT64_MIN);
  EXPECT_EQ(i, -1);
  EXPECT_EQ(listed(problems),
            "neg must be a whole number >= 0; big is out of range; big is out of range; ");
}

TEST(JsonFields, AFieldReaderNamesItsFileAndFlagsWhatItDidNotRead) {
  const Json j = Json::parse(R"({"port": 80, "colour": "red", "travel": 3, "faults": ["a", 2]})");
  std::vector<Error> problems;
  FieldReader r(j, "transport", problems, "machines/router.json");
  int port = 0;
  std::vector<std::string> faults{"kept"};
  EXPECT_TRUE(r.read("port", port));
  EXPECT_EQ(r.object("travel"), nullptr);
  EXPECT_FALSE(r.read("faults", faults));
  r.reject_unknown();
  r.problem("", "needs a device");
  EXPECT_EQ(port, 80);
  EXPECT_EQ(faults, std::vector<std::string>{"kept"});
  EXPECT_EQ(listed(problems),
            "transport.travel must be an object; transport.faults[1] must be a string; "
            "transport.colour is not a known field; transport needs a device; ");
  for (const auto& p : problems) EXPECT_EQ(p.file, "machines/router.json");
}

}  // namespace
}  // namespace basso::json_fields
