// What the PST and MATPOWER importers share (core/io/case_import.hpp).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/io/case.hpp"
#include "core/io/matlab_data.hpp"

namespace wadc::import {

// Numbers parallel circuits between the same two buses 1, 2, ... in the order given.
inline void NumberCircuits(std::vector<Branch>* branches) {
  std::map<std::pair<int, int>, int> seen;
  for (Branch& br : *branches) {
    br.circuit = ++seen[{std::min(br.from, br.to), std::max(br.from, br.to)}];
  }
}

// Row `row`'s bus number in `column`, which must be a bus of `bus_ids`.
inline int KnownBus(const MatlabData& data, const MatlabMatrix& m, int row, int column,
                    const std::string& field, const std::map<int, int>& bus_ids) {
  const int id = data.IntegerEntry(m, row, column, field);
  if (!bus_ids.count(id)) {
    data.Fail(m, row, column, field, "expected a bus of the bus matrix, got " + std::to_string(id));
  }
  return id;
}

inline double Positive(const MatlabData& data, const MatlabMatrix& m, int row, int column,
                       const std::string& field) {
  const double v = data.Entry(m, row, column, field);
  if (!(v > 0.0)) data.Fail(m, row, column, field, "expected a positive number");
  return v;
}

inline double NonNegative(const MatlabData& data, const MatlabMatrix& m, int row, int column,
                          const std::string& field) {
  const double v = data.Entry(m, row, column, field);
  if (!(v >= 0.0)) data.Fail(m, row, column, field, "expected a number >= 0");
  return v;
}

// The source file's name without its folders, for the case's name and header.
inline std::string FileName(const std::string& path) {
  return path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
}

}  // namespace wadc::import
