// Matrices as CSV files: one row per line, comma separated, an optional header line.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace wadc {

void WriteMatrixCsv(const std::string& path, const Eigen::MatrixXd& m,
                    const std::vector<std::string>& header = {});

// Reads a numeric CSV; a first line without any number is a header and skipped. Ragged rows,
// non-numbers and non-finite values are InputErrors naming file, line and column.
Eigen::MatrixXd ReadMatrixCsv(const std::string& path);

// The named columns of a CSV with a header line, in the order asked; other columns may hold
// anything (NaN, text). A missing column or a non-finite value in one asked for is an
// InputError naming file, line and column.
Eigen::MatrixXd ReadCsvColumns(const std::string& path, const std::vector<std::string>& columns);

}  // namespace wadc
