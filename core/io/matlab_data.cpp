#include "core/io/matlab_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace wadc {

namespace {

struct Token {
  enum class Kind { kNumber, kName, kString, kSymbol, kLineEnd, kEnd } kind = Kind::kEnd;
  std::string text;
  double value = 0.0;
  int line = 0;
};

bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool IsNameChar(char c) { return IsNameStart(c) || IsDigit(c); }

std::string Trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// Splits the script into tokens. A line end is a token of its own (it ends a statement and,
// inside brackets, a row); comments and continuations produce none.
class Lexer {
 public:
  Lexer(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  std::vector<Token> Tokens() {
    std::vector<Token> out;
    SkipBlockComments();
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r') {
        space_before_ = true;
        ++pos_;
      } else if (c == '%') {
        SkipToLineEnd();
      } else if (c == '\n') {
        out.push_back({Token::Kind::kLineEnd, "\n", 0.0, line_});
        NextLine();
      } else if (text_.compare(pos_, 3, "...") == 0) {
        SkipToLineEnd();
        if (pos_ < text_.size()) NextLine();
        space_before_ = true;
      } else {
        out.push_back(Next(out.empty() ? nullptr : &out.back()));
        space_before_ = false;
      }
    }
    out.push_back({Token::Kind::kEnd, "end of file", 0.0, line_});
    return out;
  }

 private:
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(fmt::format("{}:{}: {}", file_, line_, message));
  }

  char At(std::size_t i) const { return i < text_.size() ? text_[i] : '\0'; }

  void SkipToLineEnd() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  void NextLine() {
    ++pos_;
    ++line_;
    space_before_ = true;
    SkipBlockComments();
  }

  // `%{` and `%}` alone on their lines enclose a block comment.
  void SkipBlockComments() {
    while (Trimmed(CurrentLine()) == "%{") {
      const int opened = line_;
      do {
        SkipToLineEnd();
        if (pos_ >= text_.size()) {
          line_ = opened;
          Fail("block comment '%{' is not closed by '%}'");
        }
        ++pos_;
        ++line_;
      } while (Trimmed(CurrentLine()) != "%}");
      SkipToLineEnd();
    }
  }

  std::string CurrentLine() const {
    const auto end = text_.find('\n', pos_);
    return text_.substr(pos_, end == std::string::npos ? std::string::npos : end - pos_);
  }

  // A sign is part of a number where it follows a blank or an opening of an element
  // (`[1 -2]` holds two numbers), as MATLAB reads matrix rows.
  bool StartsSignedNumber(const Token* previous) const {
    const char c = text_[pos_];
    if (c != '-' && c != '+') return false;
    const bool digit_follows =
        IsDigit(At(pos_ + 1)) || (At(pos_ + 1) == '.' && IsDigit(At(pos_ + 2)));
    if (!digit_follows) return false;
    if (previous == nullptr || previous->kind == Token::Kind::kLineEnd) return true;
    if (previous->kind == Token::Kind::kSymbol)
      return std::string("[(,;=").find(previous->text) != std::string::npos;
    return space_before_;
  }

  bool TransposeMayFollow(const Token* previous) const {
    if (previous == nullptr || space_before_) return false;
    return previous->kind == Token::Kind::kName || previous->kind == Token::Kind::kNumber ||
           (previous->kind == Token::Kind::kSymbol &&
            std::string(")]}'").find(previous->text) != std::string::npos);
  }

  Token Next(const Token* previous) {
    const char c = text_[pos_];
    if (IsDigit(c) || (c == '.' && IsDigit(At(pos_ + 1))) || StartsSignedNumber(previous)) {
      return Number();
    }
    if (IsNameStart(c)) return Name();
    if ((c == '\'' && !TransposeMayFollow(previous)) || c == '"') return String(c);
    ++pos_;
    return {Token::Kind::kSymbol, std::string(1, c), 0.0, line_};
  }

  Token Number() {
    const std::size_t start = pos_;
    if (text_[pos_] == '-' || text_[pos_] == '+') ++pos_;
    while (IsDigit(At(pos_))) ++pos_;
    // A point after the digits is the number's unless it begins `...` or an element-wise
    // operator (`.*`, `./`, `.^`, `.'`).
    if (At(pos_) == '.' && std::string(".*/^\\'").find(At(pos_ + 1)) == std::string::npos) {
      ++pos_;
      while (IsDigit(At(pos_))) ++pos_;
    }
    const char e = At(pos_);
    if (e == 'e' || e == 'E' || e == 'd' || e == 'D') {
      std::size_t p = pos_ + 1;
      if (At(p) == '+' || At(p) == '-') ++p;
      if (IsDigit(At(p))) {
        pos_ = p;
        while (IsDigit(At(pos_))) ++pos_;
      }
    }
    std::string literal = text_.substr(start, pos_ - start);
    std::replace_if(
        literal.begin(), literal.end(), [](char ch) { return ch == 'd' || ch == 'D'; }, 'e');
    const char* first = literal.c_str() + (literal[0] == '+' ? 1 : 0);
    double value = 0.0;
    const auto [end, error] = std::from_chars(first, literal.c_str() + literal.size(), value);
    if (error != std::errc() || end != literal.c_str() + literal.size() || !std::isfinite(value)) {
      Fail("number '" + literal + "' is not a finite double");
    }
    return {Token::Kind::kNumber, literal, value, line_};
  }

  Token Name() {
    const std::size_t start = pos_;
    while (IsNameChar(At(pos_)) || (At(pos_) == '.' && IsNameStart(At(pos_ + 1)))) ++pos_;
    return {Token::Kind::kName, text_.substr(start, pos_ - start), 0.0, line_};
  }

  Token String(char quote) {
    std::string value;
    ++pos_;
    while (true) {
      if (pos_ >= text_.size() || text_[pos_] == '\n') Fail("string is not closed on its line");
      if (text_[pos_] == quote) {
        if (At(pos_ + 1) != quote) break;
        ++pos_;  // a doubled quote stands for one
      }
      value += text_[pos_++];
    }
    ++pos_;
    return {Token::Kind::kString, value, 0.0, line_};
  }

  const std::string& text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  bool space_before_ = true;
};

bool IsSymbol(const Token& t, const char* s) {
  return t.kind == Token::Kind::kSymbol && t.text == s;
}

bool EndsStatement(const Token& t) {
  return t.kind == Token::Kind::kLineEnd || t.kind == Token::Kind::kEnd || IsSymbol(t, ";") ||
         IsSymbol(t, ",");
}

std::string Describe(const Token& t) {
  if (t.kind == Token::Kind::kLineEnd) return "the line end";
  if (t.kind == Token::Kind::kEnd) return "the end of the file";
  return "'" + t.text + "'";
}

}  // namespace

// The statements of a tokenized script, one at a time.
class MatlabParser {
 public:
  MatlabParser(std::vector<Token> tokens, MatlabData* data)
      : tokens_(std::move(tokens)), data_(data) {}

  void Run() {
    while (Peek().kind != Token::Kind::kEnd) {
      if (EndsStatement(Peek())) {
        ++at_;
      } else {
        Statement();
      }
    }
  }

 private:
  const Token& Peek(std::size_t ahead = 0) const {
    return tokens_[std::min(at_ + ahead, tokens_.size() - 1)];
  }
  const Token& Take() {
    const Token& t = Peek();
    if (at_ < tokens_.size() - 1) ++at_;
    return t;
  }

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(fmt::format("{}:{}: {}", data_->file_, line, message));
  }

  void Statement() {
    const Token& first = Peek();
    if (first.kind == Token::Kind::kName && first.text == "function") return SkipLine();
    if (first.kind == Token::Kind::kName && IsSymbol(Peek(1), "=") && !IsSymbol(Peek(2), "=")) {
      return Assignment();
    }
    if (first.kind == Token::Kind::kName && IsSymbol(Peek(1), "(")) return IndexedAssignment();
    SkipStatement();
  }

  void SkipLine() {
    while (Peek().kind != Token::Kind::kLineEnd && Peek().kind != Token::Kind::kEnd) Take();
  }

  // Skips to the end of the statement, over brackets; returns whether it assigns at depth 0.
  bool SkipStatement() {
    int depth = 0;
    bool assigns = false;
    while (Peek().kind != Token::Kind::kEnd && (depth > 0 || !EndsStatement(Peek()))) {
      const Token& t = Take();
      if (IsSymbol(t, "(") || IsSymbol(t, "[") || IsSymbol(t, "{")) ++depth;
      if (IsSymbol(t, ")") || IsSymbol(t, "]") || IsSymbol(t, "}")) depth = std::max(0, depth - 1);
      if (depth == 0 && IsSymbol(t, "=") && !IsSymbol(Peek(), "=")) assigns = true;
    }
    return assigns;
  }

  void Assignment() {
    const Token name = Take();
    Take();  // '='
    const Token& value = Peek();
    if (IsSymbol(value, "[")) {
      Take();
      std::string why_not_data;
      MatlabMatrix m = MatrixBody(name, &why_not_data);
      if (!why_not_data.empty()) return Unreadable(name.text, why_not_data);
      if (EndsStatement(Peek())) return Define(std::move(m));
    } else if (value.kind == Token::Kind::kNumber && EndsStatement(Peek(1))) {
      Take();
      return Define(MatlabMatrix{name.text, name.line, {{value.value}}, {value.line}});
    } else if (value.kind == Token::Kind::kString && EndsStatement(Peek(1))) {
      Take();
      Forget(name.text);
      data_->strings_[name.text] = value.text;
      return Remember(name.text);
    }
    SkipStatement();
    Computed(name.text, name.line);
  }

  // The rows up to the closing ']'. Where they are not a matrix of numbers, `why_not_data`
  // says why and the rest up to the ']' is skipped.
  MatlabMatrix MatrixBody(const Token& name, std::string* why_not_data) {
    MatlabMatrix m{name.text, name.line, {}, {}};
    std::vector<double> row;
    int row_line = 0;
    bool closed = false;  // the ']' taken
    const auto not_data = [&](int line, const std::string& why) {
      *why_not_data = fmt::format("{}:{}: {}", data_->file_, line, why);
      if (!closed) SkipToClosingBracket(name);
      return m;
    };
    const auto end_row = [&] {
      if (row.empty()) return true;
      if (!m.rows.empty() && row.size() != m.rows.front().size()) return false;
      m.rows.push_back(std::move(row));
      m.row_lines.push_back(row_line);
      row.clear();
      return true;
    };
    const auto ragged = [&] {
      return not_data(row_line, fmt::format("{} row {} has {} columns, row 1 has {}", m.name,
                                            m.rows.size() + 1, row.size(), m.rows.front().size()));
    };
    while (true) {
      const Token& t = Peek();
      if (t.kind == Token::Kind::kEnd) {
        Fail(name.line, fmt::format("'{} = [' is not closed by ']'", m.name));
      }
      if (t.kind != Token::Kind::kNumber && t.kind != Token::Kind::kLineEnd && !IsSymbol(t, ";") &&
          !IsSymbol(t, "]") && !IsSymbol(t, ",")) {
        return not_data(t.line, fmt::format("{} row {}: expected a number, got {}", m.name,
                                            m.rows.size() + 1, Describe(t)));
      }
      Take();
      if (t.kind == Token::Kind::kNumber) {
        if (row.empty()) row_line = t.line;
        row.push_back(t.value);
      } else if ((t.kind == Token::Kind::kLineEnd || IsSymbol(t, ";")) && !end_row()) {
        return ragged();
      } else if (IsSymbol(t, "]")) {
        closed = true;
        if (!end_row()) return ragged();
        return m;
      }
    }
  }

  // Past the ']' that closes `name`'s '[' (brackets nest) and the rest of the statement.
  void SkipToClosingBracket(const Token& name) {
    int depth = 1;
    while (depth > 0) {
      const Token& t = Take();
      if (t.kind == Token::Kind::kEnd) {
        Fail(name.line, fmt::format("'{} = [' is not closed by ']'", name.text));
      }
      if (IsSymbol(t, "[")) ++depth;
      if (IsSymbol(t, "]")) --depth;
    }
    SkipStatement();
  }

  // `m(:, a:b) = m(:, a:b) / k` or `* k`: the column scaling the data files use. Any other
  // indexed assignment leaves `m` unevaluated.
  void IndexedAssignment() {
    const Token name = Peek();
    const std::size_t start = at_;
    int first = 0, last = 0;
    Take();
    if (ColumnRange(&first, &last) && IsSymbol(Take(), "=")) {
      int first2 = 0, last2 = 0;
      const Token& again = Take();
      if (again.kind == Token::Kind::kName && again.text == name.text &&
          ColumnRange(&first2, &last2) && first2 == first && last2 == last) {
        const Token& op = Take();
        const Token& k = Take();
        if ((IsSymbol(op, "/") || IsSymbol(op, "*")) && k.kind == Token::Kind::kNumber &&
            EndsStatement(Peek())) {
          return ScaleColumns(name, first, last, IsSymbol(op, "/") ? 1.0 / k.value : k.value);
        }
      }
    }
    at_ = start;
    if (SkipStatement()) Computed(name.text, name.line);
  }

  // `(:, a)` or `(:, a:b)`, columns from 1.
  bool ColumnRange(int* first, int* last) {
    if (!IsSymbol(Take(), "(") || !IsSymbol(Take(), ":") || !IsSymbol(Take(), ",")) return false;
    const Token& a = Take();
    if (a.kind != Token::Kind::kNumber) return false;
    *first = *last = static_cast<int>(a.value);
    if (IsSymbol(Peek(), ":")) {
      Take();
      const Token& b = Take();
      if (b.kind != Token::Kind::kNumber) return false;
      *last = static_cast<int>(b.value);
    }
    return IsSymbol(Take(), ")") && *first >= 1 && *first <= *last;
  }

  void ScaleColumns(const Token& name, int first, int last, double factor) {
    const auto it = data_->matrices_.find(name.text);
    if (it == data_->matrices_.end()) {
      return Computed(name.text, name.line);
    }
    MatlabMatrix& m = it->second;
    if (last > m.columns()) {
      Fail(name.line, fmt::format("{}(:, {}:{}) names columns beyond the matrix's {}", m.name,
                                  first, last, m.columns()));
    }
    for (auto& row : m.rows) {
      for (int c = first - 1; c < last; ++c) row[c] *= factor;
    }
  }

  void Define(MatlabMatrix m) {
    Forget(m.name);
    const std::string name = m.name;
    data_->matrices_[name] = std::move(m);
    Remember(name);
  }

  void Computed(const std::string& name, int line) {
    Unreadable(name, fmt::format("{}:{}: '{}' is computed or changed by a statement the "
                                 "importer does not evaluate (it reads data; expected "
                                 "'{} = [ numbers ];')",
                                 data_->file_, line, name, name));
  }

  void Unreadable(const std::string& name, const std::string& why) {
    Forget(name);
    data_->unreadable_[name] = why;
  }

  void Forget(const std::string& name) {
    data_->matrices_.erase(name);
    data_->strings_.erase(name);
    data_->unreadable_.erase(name);
  }

  void Remember(const std::string& name) {
    auto& names = data_->names_;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }

  std::vector<Token> tokens_;
  std::size_t at_ = 0;
  MatlabData* data_;
};

MatlabData MatlabData::LoadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

MatlabData MatlabData::Parse(const std::string& text, const std::string& file) {
  MatlabData data;
  data.file_ = file;
  MatlabParser(Lexer(text, file).Tokens(), &data).Run();
  return data;
}

const MatlabMatrix& MatlabData::Matrix(const std::string& name) const {
  const auto it = matrices_.find(name);
  if (it != matrices_.end()) return it->second;
  const auto unreadable = unreadable_.find(name);
  if (unreadable != unreadable_.end()) throw InputError(unreadable->second);
  throw InputError(fmt::format("{}: no matrix '{}' (expected an assignment '{} = [ ... ];')", file_,
                               name, name));
}

double MatlabData::Scalar(const std::string& name) const {
  const MatlabMatrix& m = Matrix(name);
  if (m.rows.size() != 1 || m.columns() != 1) {
    throw InputError(fmt::format("{}:{}: '{}': expected a single number", file_, m.line, name));
  }
  return m.rows[0][0];
}

std::string MatlabData::String(const std::string& name) const {
  const auto it = strings_.find(name);
  if (it != strings_.end()) return it->second;
  throw InputError(fmt::format("{}: no string '{}' (expected '{} = '...';')", file_, name, name));
}

double MatlabData::Entry(const MatlabMatrix& m, int row, int column,
                         const std::string& field) const {
  if (column >= m.columns()) {
    Fail(m, row, column, field,
         fmt::format("expected at least {} columns, the matrix has {}", column + 1, m.columns()));
  }
  return m.rows[row][column];
}

int MatlabData::IntegerEntry(const MatlabMatrix& m, int row, int column,
                             const std::string& field) const {
  const double v = Entry(m, row, column, field);
  if (v != std::floor(v) || std::abs(v) > 1e9) {
    Fail(m, row, column, field, fmt::format("expected an integer, got {}", v));
  }
  return static_cast<int>(v);
}

void MatlabData::Fail(const MatlabMatrix& m, int row, int column, const std::string& field,
                      const std::string& expectation) const {
  const int line = row < static_cast<int>(m.row_lines.size()) ? m.row_lines[row] : m.line;
  throw InputError(fmt::format("{}:{}: {} row {} column {} ({}): {}", file_, line, m.name, row + 1,
                               column + 1, field, expectation));
}

}  // namespace wadc
