#include "core/io/yaml_node.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string_view>

#include "core/error.hpp"

namespace wadc {

std::string PathBeside(const std::string& file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

YamlNode YamlNode::LoadFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path + ": no such file");
  }
  try {
    return YamlNode(YAML::LoadFile(path), path, "");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not valid YAML: " + e.what());
  }
}

YamlNode YamlNode::LoadText(const std::string& text, const std::string& name) {
  try {
    return YamlNode(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    throw InputError(name + ": not valid YAML: " + e.what());
  }
}

YamlNode::YamlNode(YAML::Node node, std::string file, std::string where)
    : node_(std::move(node)), file_(std::move(file)), where_(std::move(where)) {}

std::string YamlNode::Path(const std::string& key) const {
  if (key.empty()) return where_.empty() ? "(top level)" : where_;
  return where_.empty() ? key : where_ + "." + key;
}

void YamlNode::Fail(const std::string& message) const { Fail("", message); }

void YamlNode::Fail(const std::string& key, const std::string& message) const {
  throw InputError(file_ + ": " + Path(key) + ": " + message);
}

bool YamlNode::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YamlNode YamlNode::operator[](const std::string& key) const {
  if (!node_.IsMap()) Fail("expected a mapping with the field '" + key + "'");
  if (!Has(key)) Fail(key, "missing (required field)");
  return YamlNode(node_[key], file_, Path(key));
}

std::vector<YamlNode> YamlNode::Elements() const {
  if (!node_.IsSequence()) Fail("expected a list");
  std::vector<YamlNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    // Name the entry by its id where it has one: "generators[4] (G5).bus".
    std::string label = where_ + "[" + std::to_string(i) + "]";
    const YAML::Node id = node_[i].IsMap() ? node_[i]["id"] : YAML::Node();
    if (id.IsDefined() && id.IsScalar()) label += " (" + id.Scalar() + ")";
    out.emplace_back(node_[i], file_, label);
  }
  return out;
}

std::vector<YamlNode> YamlNode::Sequence(const std::string& key) const {
  return (*this)[key].Elements();
}

double YamlNode::Number() const {
  if (!node_.IsScalar()) Fail("expected a number");
  try {
    const double v = node_.as<double>();
    if (!std::isfinite(v)) Fail("expected a finite number, got '" + node_.Scalar() + "'");
    return v;
  } catch (const YAML::Exception&) {
    Fail("expected a number, got '" + node_.Scalar() + "'");
  }
}

double YamlNode::Number(const std::string& key) const { return (*this)[key].Number(); }

double YamlNode::Number(const std::string& key, double fallback) const {
  return Has(key) ? Number(key) : fallback;
}

double YamlNode::PositiveNumber(const std::string& key) const {
  const double v = Number(key);
  if (!(v > 0.0)) Fail(key, "expected a positive number, got " + std::to_string(v));
  return v;
}

double YamlNode::NonNegativeNumber(const std::string& key, double fallback) const {
  const double v = Number(key, fallback);
  if (v < 0.0) Fail(key, "expected a number >= 0, got " + std::to_string(v));
  return v;
}

int YamlNode::Integer() const {
  const double v = Number();
  if (v != std::floor(v) || std::abs(v) > 1e9) Fail("expected an integer, got " + node_.Scalar());
  return static_cast<int>(v);
}

int YamlNode::Integer(const std::string& key) const { return (*this)[key].Integer(); }

int YamlNode::Integer(const std::string& key, int fallback) const {
  return Has(key) ? Integer(key) : fallback;
}

std::string YamlNode::String() const {
  if (!node_.IsScalar()) Fail("expected a text value");
  return node_.Scalar();
}

std::string YamlNode::String(const std::string& key) const { return (*this)[key].String(); }

std::string YamlNode::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

bool YamlNode::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  const YamlNode child = (*this)[key];
  try {
    return child.node_.as<bool>();
  } catch (const YAML::Exception&) {
    child.Fail("expected true or false");
  }
}

void YamlNode::ExpectOnly(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) Fail("expected a mapping");
  std::string list;
  for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  for (const auto& entry : node_) {
    // A key may be a list or a mapping in YAML ("? [a, b]"); a field name is text.
    if (!entry.first.IsScalar())
      Fail("a key that is no field name (expected one of: " + list + ")");
    const std::string key = entry.first.Scalar();
    const bool known =
        std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
    if (!known) Fail(key, "unknown field (expected one of: " + list + ")");
  }
}

}  // namespace wadc
