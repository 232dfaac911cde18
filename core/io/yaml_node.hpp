// A YAML node that remembers the file and the path that lead to it, so that every
// complaint about the input says where it is ("case.yaml: generators[3].xd: ...").
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

namespace wadc {

// A path named inside `file`, resolved against the file's folder (absolute paths stay).
std::string PathBeside(const std::string& file, const std::string& relative);

class YamlNode {
 public:
  // Parses `path`; a missing file or a syntax error is an InputError naming the file.
  static YamlNode LoadFile(const std::string& path);
  // Parses `text`, which errors call `name`.
  static YamlNode LoadText(const std::string& text, const std::string& name);

  YamlNode(YAML::Node node, std::string file, std::string where);

  bool Has(const std::string& key) const;
  YamlNode operator[](const std::string& key) const;             // required child
  std::vector<YamlNode> Sequence(const std::string& key) const;  // required sequence
  std::vector<YamlNode> Elements() const;                        // this node as a sequence

  double Number() const;
  double Number(const std::string& key) const;
  double Number(const std::string& key, double fallback) const;
  double PositiveNumber(const std::string& key) const;
  double NonNegativeNumber(const std::string& key, double fallback) const;
  int Integer() const;
  int Integer(const std::string& key) const;
  int Integer(const std::string& key, int fallback) const;
  std::string String() const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  bool Bool(const std::string& key, bool fallback) const;

  // Rejects keys outside `allowed`, so that a misspelt optional field is not silently ignored.
  void ExpectOnly(std::initializer_list<const char*> allowed) const;

  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

  // Throws InputError "<file>: <where>[.key]: <message>".
  [[noreturn]] void Fail(const std::string& message) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  std::string Path(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string where_;
};

}  // namespace wadc
