// Slow coherency (core/analysis/coherency.hpp): groups, their buses and tie lines.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "core/analysis/coherency.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/error.hpp"
#include "core/io/case.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using ::testing::HasSubstr;

// Two pairs of machines, each pair tied strongly at its own bus, the pairs joined by one
// weak line: the slowest oscillation swings pair against pair.
Case TwoClusters() {
  const Case ieee68 = LoadCase(test::Ieee68());
  Case c;
  c.name = "two clusters";
  c.source_file = "two_clusters.yaml";
  c.areas = {{1, "one"}};
  for (int id = 1; id <= 4; ++id) {
    Bus b;
    b.id = id;
    b.area = 1;
    b.type = id == 1 ? BusType::kSlack : BusType::kPV;
    b.p_gen = id <= 2 ? 1.0 : 0.8;
    c.buses.push_back(b);
    Generator g = ieee68.generators[0];
    g.id = "G" + std::to_string(id);
    g.bus = id;
    c.generators.push_back(g);
  }
  for (int id : {5, 6}) {
    Bus b;
    b.id = id;
    b.area = 1;
    b.p_load = 1.8;
    b.q_load = 0.3;
    c.buses.push_back(b);
  }
  const auto line = [&](int from, int to, double x) {
    Branch br;
    br.from = from;
    br.to = to;
    br.x = x;
    c.branches.push_back(br);
  };
  line(1, 5, 0.02);
  line(2, 5, 0.02);
  line(3, 6, 0.02);
  line(4, 6, 0.02);
  line(5, 6, 0.4);
  return c;
}

TEST(SlowCoherency, FindsTheTwoClustersAndTheirTie) {
  const Case c = TwoClusters();
  const CoherentGroups groups = SlowCoherency(c, SolvePowerFlow(c), 2);
  ASSERT_EQ(groups.num_groups(), 2);
  const auto& of = groups.group_of_generator;
  EXPECT_EQ(of[0], of[1]);
  EXPECT_EQ(of[2], of[3]);
  EXPECT_NE(of[0], of[2]);
  EXPECT_EQ(groups.group_of_bus[4], of[0]);  // each load bus with its pair
  EXPECT_EQ(groups.group_of_bus[5], of[2]);
  EXPECT_EQ(groups.tie_lines, std::vector<int>{4});
  EXPECT_EQ(groups.slow_mode_hz(0), 0.0);  // the common motion
  EXPECT_GT(groups.slow_mode_hz(1), 0.0);
  const Case with_areas = WithCoherentAreas(c, groups);
  EXPECT_EQ(with_areas.communication, (std::vector<std::pair<int, int>>{{1, 2}}));
}

TEST(SlowCoherency, OneGroupAndOneGroupPerMachineAreTheLimits) {
  const Case c = TwoClusters();
  const PowerFlowResult pf = SolvePowerFlow(c);
  const CoherentGroups one = SlowCoherency(c, pf, 1);
  EXPECT_EQ(one.group_of_generator, std::vector<int>(4, 0));
  EXPECT_TRUE(one.tie_lines.empty());
  const CoherentGroups each = SlowCoherency(c, pf, 4);
  EXPECT_EQ(std::set<int>(each.group_of_generator.begin(), each.group_of_generator.end()).size(),
            4u);
}

TEST(SlowCoherency, RefusesImpossibleGroupCountsAndMachinesWithoutData) {
  Case c = TwoClusters();
  const PowerFlowResult pf = SolvePowerFlow(c);
  EXPECT_THAT([&] { SlowCoherency(c, pf, 5); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("expected 1 to 4")));
  c.generators[2].has_dynamics = false;
  EXPECT_THAT([&] { SlowCoherency(c, pf, 2); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("G3 (bus 3)")));
}

// The 68-bus system's five areas (shared/data README: NETS, NYPS and three equivalent
// areas) are its slow-coherent groups, and their tie lines join the areas the README
// lists: 1-2, 2-3, 3-4, 4-5, 5-2.
TEST(SlowCoherency, Ieee68FiveGroupsAreThePapersAreas) {
  const Case c = LoadCase(test::Ieee68());
  const CoherentGroups groups = SlowCoherency(c, SolvePowerFlow(c), 5);
  EXPECT_EQ(GeneratorsInMatchingArea(c, groups), 16);
  std::map<int, int> area_of_group;
  for (int g = 0; g < 16; ++g) area_of_group[groups.group_of_generator[g]] = c.AreaOfGenerator(g);
  std::set<std::pair<int, int>> ties;
  for (const auto& [a, b] : WithCoherentAreas(c, groups).communication) {
    const int p = area_of_group.at(a - 1), q = area_of_group.at(b - 1);
    ties.insert({std::min(p, q), std::max(p, q)});
  }
  EXPECT_EQ(ties, (std::set<std::pair<int, int>>{{1, 2}, {2, 3}, {3, 4}, {4, 5}, {2, 5}}));
}

}  // namespace
}  // namespace wadc
