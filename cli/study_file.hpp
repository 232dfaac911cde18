// The study file of `wadc reproduce` (scenarios/reproduce/section5.yaml; docs/reproduce.md,
// "The study file"): Section V as data — the designs, the test sets, which designs run on
// which sets, the trace figures and the profiles — read into plain data.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/control/delay_compensator.hpp"
#include "core/experiments/test_sets.hpp"

namespace wadc::cli::reproduce {

struct StudyDesign {
  std::string name;       // as the results name it: "VSC-Risk", "DC-15"
  std::string gain;       // stem in the gains folder; empty: no WADC
  std::string train;      // its training scenario (empty: not trained by reproduce)
  std::string judged_by;  // the training scenario whose c judges it (default: `train`)
  std::optional<DelayCompensatorSpec> compensator;
};

struct StudySpec {
  std::string name;                                     // results/<name>.csv
  std::vector<std::pair<std::string, double>> sets;     // set and its level
  std::vector<std::pair<std::string, double>> designs;  // design and its level (NaN: the set's)
};

struct TraceSpec {
  std::string figure, caption, study;
  std::string set;                    // every design on the worst scenario of this set ...
  std::vector<std::string> worst_of;  // ... or each design on the worst of each of these
  std::vector<std::string> designs;
};

struct Profile {
  std::string name;  // quick | paper
  int scenarios_per_set = 10;
  bool retrain = false;                  // train every design first instead of the shipped gains
  int dds_worst_per_design = 1;          // worst scenarios of the DDS set run over DDS ...
  std::vector<std::string> dds_designs;  // ... for these designs
};

struct StudyFile {
  std::string file;
  std::string case_file, gains_dir;  // resolved beside the file
  std::vector<StudyDesign> designs;
  std::vector<std::string> required;
  std::vector<TestSetSpec> sets;  // count and seed: the run's
  std::vector<StudySpec> studies;
  std::vector<TraceSpec> traces;
  std::vector<std::string> modes, curves, risk;
  std::string dds_set;
  std::vector<Profile> profiles;

  const StudyDesign* Design(const std::string& name) const;
  const TestSetSpec& Set(const std::string& name) const;
  Profile ProfileNamed(const std::string& name) const;  // InputError naming the choices
};

// Reads and checks a study file: every design, set and study it names exists, paths resolved
// beside it; InputError naming the file, field and expectation.
StudyFile LoadStudyFile(const std::string& path);

// The shipped one: scenarios/reproduce/section5.yaml.
std::string DefaultStudyFile();

}  // namespace wadc::cli::reproduce
