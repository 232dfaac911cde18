// Runs of designs over test sets, in parallel on all cores, into one results CSV per study
// that a killed run resumes: each finished run is appended to <csv>.partial at once (a torn
// last line is dropped on resume), and the whole table is renamed into place at the end.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/experiments/scenario_runs.hpp"

namespace wadc {

struct SweepJob {
  std::string study;          // "delay"
  std::string set;            // "delay-0.10"
  double level = 0.0;         // h_max s, c ratio, OP %, loss p
  std::string scenario;       // "s017"
  std::string scenario_file;  // the set's YAML
  int design = 0;             // index into the sweep's designs
};

// The results CSV's columns, in order.
extern const char* const kSweepColumns;

// One run the sweep needs: a design on a test scenario.
struct SweepRun {
  std::string label;  // "delay-0.10/s017 VSC-Risk"
  std::string scenario_file;
  const DesignUnderTest* design = nullptr;
};

// Does every run and calls done(n, measures) as run n finishes, one call at a time: in this
// process (InProcessRuns), or elsewhere (wadc reproduce --workers: scenario workers over DDS).
// A run's measures depend only on its scenario, design, r and watched generator, so where it
// runs does not change them.
using RunDone = std::function<void(int, const RunMeasures&)>;
using RunsFn = std::function<void(const std::vector<SweepRun>& runs, double r,
                                  int watched_generator, const RunDone& done)>;
RunsFn InProcessRuns(int threads);  // threads 0: every core

struct SweepOptions {
  double r = 1.0;             // input weight of the objective
  int watched_generator = 2;  // the paper's bus 3 (G3)
  int threads = 0;            // 0: every core
  RunsFn runs;                // empty: InProcessRuns(threads)
  // Called after each run with (runs done, runs in all, runs resumed from the partial file).
  std::function<void(int, int, int)> progress;
};

// Runs every job not already in `csv` or its partial file; writes `csv` whole at the end
// (rows in job order). Returns the number of runs done now (not resumed).
int RunSweep(const std::vector<SweepJob>& jobs, const std::vector<DesignUnderTest>& designs,
             const SweepOptions& options, const std::string& csv);

}  // namespace wadc
