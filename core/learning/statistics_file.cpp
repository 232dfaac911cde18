#include "core/learning/statistics_file.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/io/matrix_io.hpp"

namespace wadc {

void SaveStatistics(const std::string& dir, const PerturbationStatistics& s) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  WriteMatrixCsv((d / "mean.csv").string(), s.mean);
  WriteMatrixCsv((d / "W.csv").string(), s.w);
  WriteMatrixCsv((d / "M3.csv").string(), s.m3);
  WriteMatrixCsv((d / "m4.csv").string(), Eigen::MatrixXd::Constant(1, 1, s.m4));
}

PerturbationStatistics LoadStatistics(const std::string& dir) {
  const std::filesystem::path d(dir);
  PerturbationStatistics s;
  s.mean = ReadMatrixCsv((d / "mean.csv").string());
  s.w = ReadMatrixCsv((d / "W.csv").string());
  s.m3 = ReadMatrixCsv((d / "M3.csv").string());
  s.m4 = ReadMatrixCsv((d / "m4.csv").string())(0, 0);
  if (s.w.rows() != s.w.cols() || s.mean.size() != s.w.rows() || s.m3.size() != s.w.rows()) {
    throw InputError(dir + ": statistics of inconsistent sizes");
  }
  return s;
}

}  // namespace wadc
