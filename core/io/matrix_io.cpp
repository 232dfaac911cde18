#include "core/io/matrix_io.hpp"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace wadc {

void WriteMatrixCsv(const std::string& path, const Eigen::MatrixXd& m,
                    const std::vector<std::string>& header) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  for (std::size_t k = 0; k < header.size(); ++k) out << (k ? "," : "") << header[k];
  if (!header.empty()) out << '\n';
  char buffer[32];
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) {
      const auto res = std::to_chars(buffer, buffer + sizeof buffer, m(i, j));
      if (j) out << ',';
      out.write(buffer, res.ptr - buffer);
    }
    out << '\n';
  }
  file.Commit();
}

namespace {

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    const auto first = field.find_first_not_of(" \t");
    const auto last = field.find_last_not_of(" \t");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  return fields;
}

bool ParseNumber(const std::string& f, double* v) {
  const auto res = std::from_chars(f.data(), f.data() + f.size(), *v);
  return !f.empty() && res.ec == std::errc() && res.ptr == f.data() + f.size();
}

// A header is a first line none of whose fields is a number; anything else is data, so a
// typo in a data row is an error, never a silently skipped row.
bool IsHeader(const std::vector<std::string>& fields) {
  double v = 0.0;
  for (const std::string& f : fields) {
    if (ParseNumber(f, &v)) return false;
  }
  return true;
}

}  // namespace

Eigen::MatrixXd ReadMatrixCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no such file");
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitFields(line);
    if (line_no == 1 && IsHeader(fields)) continue;
    std::vector<double> row(fields.size());
    for (std::size_t col = 0; col < fields.size(); ++col) {
      if (!ParseNumber(fields[col], &row[col]) || !std::isfinite(row[col])) {
        throw InputError(path + ": line " + std::to_string(line_no) + ", column " +
                         std::to_string(col + 1) + ": expected a finite number, got '" +
                         fields[col] + "'");
      }
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      throw InputError(path + ": line " + std::to_string(line_no) + ": " +
                       std::to_string(row.size()) + " columns, expected " +
                       std::to_string(rows.front().size()));
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path + ": no numeric rows");
  Eigen::MatrixXd m(rows.size(), rows.front().size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j];
  }
  return m;
}

Eigen::MatrixXd ReadCsvColumns(const std::string& path, const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no such file");
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitFields(line);
  std::vector<std::size_t> index;
  for (const std::string& c : columns) {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end()) throw InputError(path + ": no column '" + c + "' in its header");
    index.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<Eigen::VectorXd> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitFields(line);
    Eigen::VectorXd row(index.size());
    for (std::size_t k = 0; k < index.size(); ++k) {
      const std::size_t col = index[k];
      double v = 0.0;
      if (col >= fields.size() || !ParseNumber(fields[col], &v) || !std::isfinite(v)) {
        throw InputError(path + ": line " + std::to_string(line_no) + ", column " +
                         std::to_string(col + 1) + " (" + columns[k] +
                         "): expected a finite number");
      }
      row(static_cast<Eigen::Index>(k)) = v;
    }
    rows.push_back(std::move(row));
  }
  Eigen::MatrixXd m(rows.size(), columns.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return m;
}

}  // namespace wadc
