#include "core/learning/sgdmax_training.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"
#include "core/io/matrix_io.hpp"
#include "core/learning/checkpoint.hpp"
#include "core/learning/design_metadata.hpp"
#include "core/learning/training_curve.hpp"
#include "core/stopwatch.hpp"

namespace wadc {

TrainingOutcome TrainSgdmax(const TrainingScenario& s, const Eigen::MatrixXd& pattern,
                            const std::filesystem::path& dir, Objective& objective,
                            Eigen::MatrixXd k, long first, bool resume, const ProgressFn& progress,
                            std::chrono::steady_clock::time_point t0) {
  TrainingOutcome out;
  out.k = std::move(k);
  out.first_iteration = first;
  const auto curve_path = dir / "curve.csv";
  // Then appended row by row on purpose: a resumed run keeps the rows before its checkpoint
  // (TruncateCurve drops a row a kill tore).
  if (resume) {
    TruncateCurve(curve_path, first);
  } else {
    StartCurve(curve_path);
  }
  std::ofstream curve(curve_path, std::ios::app);
  for (long j = first; j < s.sgdmax.iterations; ++j) {
    IterationRecord rec = SgdmaxIteration(objective, out.k, pattern, s.sgdmax, j);
    curve << CurveRow(rec) << '\n';
    out.curve.push_back(rec);
    if (progress) progress(rec, s.sgdmax.iterations);
    if ((j + 1) % s.checkpoint_every == 0 || j + 1 == s.sgdmax.iterations) {
      curve.flush();
      WriteCheckpoint(dir, j + 1, out.k);
    }
  }
  out.wall_s = SecondsSince(t0);
  WriteMatrixCsv((dir / "K.csv").string(), out.k);
  nlohmann::json meta = DesignMetadata(s, pattern, out.wall_s, first);
  meta["optimizer"] = "sgdmax";
  meta["lambda_max"] = s.lambda_max;
  meta["iterations"] = s.sgdmax.iterations;
  meta["samples"] = s.sgdmax.samples;
  meta["radius"] = s.sgdmax.radius;
  meta["step"] = s.sgdmax.step;
  meta["estimator"] = s.sgdmax.baseline ? "baseline" : "one_point";
  WriteFileAtomically((dir / "K.json").string(), meta.dump(2) + "\n");
  return out;
}

}  // namespace wadc
