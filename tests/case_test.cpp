#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/io/case.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using test::ReadFile;
using test::WriteTemp;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(Case, Ieee68HasThePapersSystem) {
  const Case c = LoadCase(test::Ieee68());
  EXPECT_EQ(c.buses.size(), 68u);
  EXPECT_EQ(c.branches.size(), 86u);
  ASSERT_EQ(c.generators.size(), 16u);
  ASSERT_EQ(c.vscs.size(), 3u);
  for (int g = 0; g < 16; ++g) EXPECT_EQ(c.generators[g].bus, g + 1);  // Gi at bus i
  const int expected_area[16] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 4, 5};
  for (int g = 0; g < 16; ++g) EXPECT_EQ(c.AreaOfGenerator(g), expected_area[g]) << g;
  EXPECT_EQ(c.vscs[0].bus, 20);
  EXPECT_EQ(c.vscs[1].bus, 42);
  EXPECT_EQ(c.vscs[2].bus, 54);
  // The paper's graph: area 2 with all, area 1 only with 2, 3-4 and 4-5.
  for (int a = 1; a <= 5; ++a) EXPECT_TRUE(c.AreasCommunicate(2, a));
  for (int a : {3, 4, 5}) EXPECT_FALSE(c.AreasCommunicate(1, a));
  EXPECT_TRUE(c.AreasCommunicate(3, 4));
  EXPECT_TRUE(c.AreasCommunicate(4, 5));
  EXPECT_FALSE(c.AreasCommunicate(3, 5));
  // G13 (200 MVA machine) converted to the 100 MVA base: H doubles, reactances halve.
  EXPECT_DOUBLE_EQ(c.generators[12].h_s, 2.0 * 248.0);
  EXPECT_DOUBLE_EQ(c.generators[12].xd_prime, 0.5 * 0.0055);
  EXPECT_EQ(c.buses[c.BusIndex(13)].type, BusType::kSlack);
}

// A copy of the small case with one edit, which must be rejected naming `field`.
void ExpectRejected(const std::string& from, const std::string& to,
                    const std::vector<std::string>& message_parts) {
  std::string edited = ReadFile(test::Wscc9());
  const auto at = edited.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  edited.replace(at, from.size(), to);
  const std::string path = WriteTemp("bad_case.yaml", edited);
  try {
    LoadCase(path);
    FAIL() << "accepted: " << to;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    for (const auto& part : message_parts) EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

TEST(Case, RejectsBadInputNamingFileAndField) {
  ExpectRejected("{from: 4, to: 5,", "{from: 4, to: 55,", {"branches[1].to", "unknown bus 55"});
  ExpectRejected("{id: 5, area: 1,", "{id: 4, area: 1,", {"buses[4] (4).id", "duplicate"});
  ExpectRejected("xd_prime: 0.1198", "xd_prime: -0.1198",
                 {"generators[1] (G2).xd_prime", "positive"});
  ExpectRejected("h_s: 6.4,", "h_s: 0,", {"generators[1] (G2).h_s", "positive"});
  ExpectRejected("td0_prime_s: 6.0,", "", {"generators[1] (G2).td0_prime_s", "missing"});
  ExpectRejected("{id: G2, bus: 2,", "{id: G1, bus: 2,", {"generators[1] (G1).id", "duplicate"});
  ExpectRejected("  - [1, 2]", "  - [1, 7]", {"communication[0][1]", "names no area"});
  ExpectRejected("{id: 8, area: 2,", "{id: 8, area: 9,", {"buses[7] (8).area", "names no area"});
  ExpectRejected("{from: 1, to: 4, x: 0.0576}", "{from: 1, to: 4, x: 0.0576, xx: 1}",
                 {"branches[0].xx", "unknown field"});
  ExpectRejected("{id: V1, bus: 8,", "{id: V1, bus: 80,", {"vscs[0] (V1).bus", "unknown bus"});
  ExpectRejected("x: 0.0625}", "x: abc}", {"branches[7].x", "expected a number"});
  // Found by the fuzz target case_yaml: a list as a key escaped as yaml-cpp's exception.
  ExpectRejected("base_mva: 100", "? [1, 2]\n: 3\nbase_mva: 100",
                 {"(top level)", "a key that is no field name"});
}

TEST(Case, RejectsMalformedYamlAndMissingFile) {
  const std::string path = WriteTemp("malformed.yaml", "buses: [1, 2\nname: x\n");
  EXPECT_THROW(
      {
        try {
          LoadCase(path);
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), AllOf(HasSubstr(path), HasSubstr("not valid YAML")));
          throw;
        }
      },
      InputError);
  EXPECT_THROW(LoadCase("/nonexistent/case.yaml"), InputError);
}

}  // namespace
}  // namespace wadc
