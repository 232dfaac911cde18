// The study file of `wadc reproduce` (cli/study_file): the shipped one names only designs,
// gains, trainings and sets that exist, and a bad one is refused naming file and field.
#include "cli/study_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "core/error.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc::cli::reproduce {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(StudyFile, TheShippedOneNamesGainsAndTrainingsThatExist) {
  const StudyFile f = LoadStudyFile(DefaultStudyFile());
  EXPECT_TRUE(fs::exists(f.case_file)) << f.case_file;
  for (const StudyDesign& d : f.designs) {
    if (d.gain.empty()) continue;
    EXPECT_TRUE(fs::exists(fs::path(f.gains_dir) / (d.gain + ".csv"))) << d.name;
    EXPECT_TRUE(fs::exists(fs::path(f.gains_dir) / (d.gain + ".evaluation.json"))) << d.name;
    if (d.train.empty()) continue;
    // The training it names makes the gain it names (the design of the scenario is its stem).
    EXPECT_EQ(LoadTrainingScenario(d.train).design, d.gain) << d.name;
    EXPECT_NO_THROW(LoadTrainingScenario(d.judged_by)) << d.name;
  }
  for (const StudySpec& s : f.studies) {
    for (const auto& [set, level] : s.sets) EXPECT_NO_THROW(f.Set(set)) << s.name;
  }
  for (const std::string& name : {"quick", "paper"}) EXPECT_NO_THROW(f.ProfileNamed(name));
}

// The shipped file with one line changed, loaded from beside it (its paths stay valid).
std::string Altered(const std::string& from, const std::string& to) {
  std::ifstream in(DefaultStudyFile());
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string::size_type at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const fs::path file = fs::path(DefaultStudyFile()).parent_path() / ".study_file_test.yaml";
  std::ofstream(file) << text;
  return file.string();
}

void ExpectRefused(const std::string& from, const std::string& to, const std::string& says) {
  const std::string file = Altered(from, to);
  try {
    LoadStudyFile(file);
    ADD_FAILURE() << "accepted: " << to;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(".study_file_test.yaml"));
    EXPECT_THAT(e.what(), HasSubstr(says));
  }
  fs::remove(file);
}

TEST(StudyFile, ABadOneIsRefusedNamingTheField) {
  ExpectRefused("designs: [VSC-OP, VSC-Risk-OP", "designs: [VSC-XX, VSC-Risk-OP",
                "no design 'VSC-XX' in designs");
  ExpectRefused("sets: [op-1, op-5, op-10]", "sets: [op-1, op-5, op-11]", "no set 'op-11'");
  ExpectRefused("kind: operating_point, max_delay_s: 0.10, percent: 1}",
                "kind: operating, max_delay_s: 0.10, percent: 1}", "kind: expected delay");
  ExpectRefused("dds_set: delay-0.10", "dds_set: delay-0.11", "no set 'delay-0.11'");
  ExpectRefused("{name: DC-15, gain: vsc, compensator:", "{name: DC-15, compensator:",
                "gain: expected a gain stem");
  ExpectRefused("required: [SG,", "requird: [SG,", "requird");
  EXPECT_THROW(LoadStudyFile(DefaultStudyFile()).ProfileNamed("fast"), InputError);
}

}  // namespace
}  // namespace wadc::cli::reproduce
