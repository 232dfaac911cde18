// A MATLAB data script (PST's data files, MATPOWER's case files) read as data, never run:
// the numeric matrices, numbers and strings it assigns to names. Matrix syntax: elements
// separated by blanks or commas, rows by `;` or line ends, `%` comments (and `%{ ... %}`
// blocks), `...` continuations. A statement that computes a name (`x = zeros(3,1)`,
// `r = [1:10]`) leaves that name unevaluated, an error only for a reader that needs it; the one
// form of in-place change the data files use, `m(:, a:b) = m(:, a:b) / k` (or `* k`), is applied.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace wadc {

struct MatlabMatrix {
  std::string name;
  int line = 0;  // where its assignment starts
  std::vector<std::vector<double>> rows;
  std::vector<int> row_lines;  // the source line of each row's first element
  int columns() const { return rows.empty() ? 0 : static_cast<int>(rows.front().size()); }
};

class MatlabData {
 public:
  // Reads `path`; a missing file or a syntax error is an InputError "<file>:<line>: ...".
  static MatlabData LoadFile(const std::string& path);
  static MatlabData Parse(const std::string& text, const std::string& file);

  bool HasMatrix(const std::string& name) const { return matrices_.count(name) > 0; }
  // The matrix `name`; an InputError naming the file when it is absent or not plain data.
  const MatlabMatrix& Matrix(const std::string& name) const;
  // A 1 x 1 matrix's value, or a string assignment's text.
  double Scalar(const std::string& name) const;
  std::string String(const std::string& name) const;
  // Every name the script assigns plain data to, in order of first assignment.
  const std::vector<std::string>& names() const { return names_; }
  const std::string& file() const { return file_; }

  // Entry (row, column) of `m`, both from 0; `field` is the column's meaning for the
  // error a missing column raises.
  double Entry(const MatlabMatrix& m, int row, int column, const std::string& field) const;
  // An entry that must be an integer (a bus or machine number).
  int IntegerEntry(const MatlabMatrix& m, int row, int column, const std::string& field) const;
  // Throws InputError "<file>:<line>: <matrix> row <r> column <c> (<field>): <expectation>",
  // rows and columns counted from 1 as MATLAB does.
  [[noreturn]] void Fail(const MatlabMatrix& m, int row, int column, const std::string& field,
                         const std::string& expectation) const;

 private:
  friend class MatlabParser;
  std::string file_;
  std::map<std::string, MatlabMatrix> matrices_;
  std::map<std::string, std::string> strings_;
  // name -> why it is no plain data (a statement not evaluated, a matrix not of numbers),
  // the error an importer that needs it raises
  std::map<std::string, std::string> unreadable_;
  std::vector<std::string> names_;
};

}  // namespace wadc
