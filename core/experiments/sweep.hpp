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

struct SweepOptions {
  double r = 1.0;             // input weight of the objective
  int watched_generator = 2;  // the paper's bus 3 (G3)
  int threads = 0;            // 0: every core
  // Called after each run with (runs done, runs in all, runs resumed from the partial file).
  std::function<void(int, int, int)> progress;
};

// Runs every job not already in `csv` or its partial file; writes `csv` whole at the end
// (rows in job order). Returns the number of runs done now (not resumed).
int RunSweep(const std::vector<SweepJob>& jobs, const std::vector<DesignUnderTest>& designs,
             const SweepOptions& options, const std::string& csv);

}  // namespace wadc
