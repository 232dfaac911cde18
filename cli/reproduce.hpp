// `wadc reproduce`: the paper's Section V end to end into one run folder (docs/reproduce.md).
// The stages (cli/reproduce_command.cpp) write CSVs; tools/section5_report.py draws the
// figures and the claim table from them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cli/study_file.hpp"
#include "core/experiments/scenario_runs.hpp"
#include "core/experiments/test_sets.hpp"

namespace wadc::cli::reproduce {

struct Settings {
  StudyFile study;  // what runs (--study; the shipped section5.yaml)
  Profile profile;  // one of the study's
  std::string out, case_file, gains_dir;
  std::uint64_t seed = 1;
  int threads = 0;
  int domain = 0;
  // --workers N: the sweeps' runs on N scenario workers over DDS (and on any that join the
  // domain), the SGDmax trainings' rollouts on N rollout workers; 0: in this process.
  int workers = 0;
  std::string participant{};  // the workers' and the sweep's participant profile; empty: loopback
  bool dds = true, report = true;
};

// A results CSV read back: one map of column to text per row.
using Rows = std::vector<std::map<std::string, std::string>>;
Rows ReadRows(const std::string& csv);

// The study's designs by the names the results use (SG, ..., DC-15, VSC-OP, VSC-Risk-PL).
std::map<std::string, DesignUnderTest> LoadDesigns(const Settings& s);

// Trains every design of the study that names a training scenario into s.out/gains/ (gain,
// curve, evaluation), as scripts/ship-designs.sh ships them; a design already trained there
// is kept. Returns the folder.
std::string RetrainDesigns(const Settings& s);

// Stages after the sweeps, each writing its files under s.out (cli/reproduce_outputs.cpp).
void WriteTraces(const Settings& s, const std::map<std::string, DesignUnderTest>& designs);
void WriteModes(const Settings& s, const std::map<std::string, DesignUnderTest>& designs);
void WriteCurvesAndRisk(const Settings& s);
void RunOverDds(const Settings& s, const std::map<std::string, DesignUnderTest>& designs);

// "delay-0.10", the folder of a set under s.out/sets.
std::string SetDir(const Settings& s, const std::string& set);

}  // namespace wadc::cli::reproduce
