// What `wadc launch`'s summary reads of the agents' reports (cli/run_summary.hpp): a
// report of the shape the agents write is read and summed; one that is not (another
// version's, a spoiled file, or what a participant sent grid_sim) is named as unreadable,
// never a crash.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/run_summary.hpp"

namespace wadc::cli {
namespace {

// One actuator, G2.dV, using G1's link and its own G2.
nlohmann::json Report() {
  const auto link = [](const std::string& g, long attacked, long stale) {
    return nlohmann::json{
        {"generator", g},
        {"delay_s", 0.05},
        {"packets_lost", 3},
        {"steps_used", 100},
        {"max_age_s", 0.07},
        {"samples_attacked", attacked},
        {"samples_refused", {{"out_of_bounds", 1}, {"too_fast", 0}, {"stale", stale}}}};
  };
  return {{"agent", "area-1"},
          {"actuators", {{{"node", "G2.dV"}, {"links", {link("G1", 7, 5), link("G2", 0, 0)}}}}},
          {"step_profile",
           {{"steps", 100},
            {"ms_per_step", {{"waiting", 1.5}}},
            {"arrival_ms", {{"area-1 PMU", {{"p50", 0.4}, {"p99", 0.9}, {"max", 2.0}}}}},
            {"cpu_ms_per_step", 0.3},
            {"context_switches_per_step", {{"voluntary", 11.0}}}}},
          {"messages_written", 10},
          {"messages_taken", 20},
          {"peak_rss_kib", 24000}};
}

TEST(RunSummary, AReportAsTheAgentsWriteItIsReadAndSummed) {
  const nlohmann::json r = Report();
  EXPECT_EQ(UnreadableBecause(r), "");
  const LinkTampering total = WamsTotals({r, r, nullptr});  // nullptr: an agent without one
  EXPECT_EQ(total.attacked, 14);
  EXPECT_EQ(total.stale, 10);
  EXPECT_EQ(total.out_of_bounds, 4);
  const nlohmann::json links = LinkSummary({r});
  EXPECT_TRUE(links.contains("G1"));
  EXPECT_FALSE(links.contains("G2")) << "a node's own SG has no link";
  EXPECT_DOUBLE_EQ(links["G1"]["loss_rate"].get<double>(), 0.03);
}

TEST(RunSummary, AReportOfAnotherShapeIsNamedUnreadable) {
  nlohmann::json no_links = Report();
  no_links["actuators"][0].erase("links");
  EXPECT_NE(UnreadableBecause(no_links).find("links"), std::string::npos)
      << UnreadableBecause(no_links);
  nlohmann::json wrong_type = Report();
  wrong_type["actuators"][0]["links"][0]["delay_s"] = "fast";
  EXPECT_NE(UnreadableBecause(wrong_type), "");
  nlohmann::json links_a_number = Report();
  links_a_number["actuators"] = {{{"links", 1}}};
  EXPECT_NE(UnreadableBecause(links_a_number), "");
  nlohmann::json profile = Report();
  profile["step_profile"]["arrival_ms"]["area-1 PMU"].erase("p99");
  EXPECT_NE(UnreadableBecause(profile).find("p99"), std::string::npos);
  nlohmann::json count = Report();
  count["messages_written"] = "many";
  EXPECT_NE(UnreadableBecause(count), "");
  nlohmann::json refused = Report();
  refused["actuators"][0]["links"][1]["samples_refused"].erase("stale");
  EXPECT_NE(UnreadableBecause(refused).find("stale"), std::string::npos);
}

}  // namespace
}  // namespace wadc::cli
