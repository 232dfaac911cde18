#include "cli/study_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/io/yaml_node.hpp"

namespace wadc::cli::reproduce {
namespace {

std::vector<std::string> Names(const YamlNode& node, const std::string& key) {
  std::vector<std::string> names;
  for (const YamlNode& n : node.Sequence(key)) names.push_back(n.String());
  return names;
}

StudyDesign ParseDesign(const YamlNode& d) {
  d.ExpectOnly({"name", "gain", "train", "judged_by", "compensator"});
  StudyDesign out;
  out.name = d.String("name");
  out.gain = d.String("gain", "");
  if (d.Has("train")) out.train = PathBeside(d.file(), d.String("train"));
  out.judged_by = d.Has("judged_by") ? PathBeside(d.file(), d.String("judged_by")) : out.train;
  if (d.Has("compensator")) {
    const YamlNode c = d["compensator"];
    c.ExpectOnly({"max_relative_error", "seed"});
    const double error = c.NonNegativeNumber("max_relative_error", 0.0);
    if (error >= 1.0) c.Fail("max_relative_error", "expected a fraction in [0, 1)");
    out.compensator = DelayCompensatorSpec{error, static_cast<std::uint64_t>(c.Integer("seed", 0))};
  }
  if (out.gain.empty() && (out.compensator || !out.train.empty())) {
    d.Fail("gain", "expected a gain stem: a compensator or a training needs a gain");
  }
  return out;
}

TestSetSpec ParseSet(const YamlNode& n) {
  n.ExpectOnly({"name", "kind", "max_delay_s", "percent", "loss", "slot_losses"});
  TestSetSpec s;
  s.name = n.String("name");
  const std::string kind = n.String("kind");
  s.max_delay_s = n.NonNegativeNumber("max_delay_s", s.max_delay_s);
  if (kind == "delay") {
    s.kind = TestSetSpec::Kind::kDelay;
  } else if (kind == "operating_point") {
    s.kind = TestSetSpec::Kind::kOperatingPoint;
    s.vsc_perturbation_percent = n.PositiveNumber("percent");
  } else if (kind == "packet_loss") {
    s.kind = TestSetSpec::Kind::kPacketLoss;
    s.loss_probability = n.PositiveNumber("loss");
    if (s.loss_probability >= 1.0) n.Fail("loss", "expected a probability in (0, 1)");
    s.slot_losses = n.Bool("slot_losses", false);
  } else {
    n.Fail("kind", "expected delay, operating_point or packet_loss, got '" + kind + "'");
  }
  return s;
}

// The level of a run on a set: what the set varies.
double SetLevel(const TestSetSpec& s) {
  switch (s.kind) {
    case TestSetSpec::Kind::kOperatingPoint:
      return s.vsc_perturbation_percent;
    case TestSetSpec::Kind::kPacketLoss:
      return s.loss_probability;
    case TestSetSpec::Kind::kDelay:
      break;
  }
  return s.max_delay_s;
}

StudySpec ParseStudy(const YamlNode& n, const StudyFile& f) {
  n.ExpectOnly({"name", "sets", "designs"});
  StudySpec s;
  s.name = n.String("name");
  for (const YamlNode& set : n.Sequence("sets")) {
    const std::string name = set.String();
    s.sets.emplace_back(name, SetLevel(f.Set(name)));
  }
  for (const YamlNode& d : n.Sequence("designs")) {
    std::string name;
    double level = std::nan("");
    if (d.IsScalar()) {
      name = d.String();
    } else {
      d.ExpectOnly({"design", "level"});
      name = d.String("design");
      level = d.Number("level");
    }
    if (!f.Design(name)) d.Fail("no design '" + name + "' in designs");
    s.designs.emplace_back(name, level);
  }
  if (s.sets.empty() || s.designs.empty()) n.Fail("expected at least one set and one design");
  return s;
}

TraceSpec ParseTrace(const YamlNode& n, const StudyFile& f) {
  n.ExpectOnly({"figure", "caption", "study", "set", "worst_of", "designs"});
  TraceSpec t{n.String("figure"),
              n.String("caption"),
              n.String("study"),
              n.String("set", ""),
              n.Has("worst_of") ? Names(n, "worst_of") : std::vector<std::string>{},
              Names(n, "designs")};
  if (t.set.empty() == t.worst_of.empty()) n.Fail("expected one of set and worst_of");
  if (!t.worst_of.empty() && t.designs.size() != 1) {
    n.Fail("designs", "expected one design for worst_of");
  }
  for (const std::string& d : t.designs) {
    if (!f.Design(d)) n.Fail("designs", "no design '" + d + "' in designs");
  }
  for (const std::string& set : t.worst_of) f.Set(set);
  if (!t.set.empty()) f.Set(t.set);
  return t;
}

Profile ParseProfile(const YamlNode& n, const StudyFile& f) {
  n.ExpectOnly({"name", "scenarios_per_set", "retrain", "dds_worst_per_design", "dds_designs"});
  Profile p{n.String("name"), n.Integer("scenarios_per_set"), n.Bool("retrain", false),
            n.Integer("dds_worst_per_design", 0), Names(n, "dds_designs")};
  if (p.scenarios_per_set < 1) n.Fail("scenarios_per_set", "expected at least 1");
  for (const std::string& d : p.dds_designs) {
    if (!f.Design(d)) n.Fail("dds_designs", "no design '" + d + "' in designs");
  }
  return p;
}

void CheckNamesKnown(const YamlNode& root, const StudyFile& f) {
  for (const char* key : {"required", "modes", "curves", "risk"}) {
    for (const std::string& d : Names(root, key)) {
      if (!f.Design(d)) root.Fail(key, "no design '" + d + "' in designs");
    }
  }
}

}  // namespace

const StudyDesign* StudyFile::Design(const std::string& name) const {
  for (const StudyDesign& d : designs) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

const TestSetSpec& StudyFile::Set(const std::string& name) const {
  for (const TestSetSpec& s : sets) {
    if (s.name == name) return s;
  }
  throw InputError(file + ": no set '" + name + "' in sets");
}

Profile StudyFile::ProfileNamed(const std::string& name) const {
  std::string names;
  for (const Profile& p : profiles) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw InputError("--profile: expected one of " + names + " (" + file + "), got '" + name + "'");
}

StudyFile LoadStudyFile(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  root.ExpectOnly({"case", "gains", "designs", "required", "formulations", "sets", "studies",
                   "traces", "modes", "curves", "risk", "dds_set", "profiles"});
  StudyFile f;
  f.file = path;
  f.case_file = PathBeside(path, root.String("case"));
  f.gains_dir = PathBeside(path, root.String("gains"));
  std::set<std::string> designs, sets;
  for (const YamlNode& d : root.Sequence("designs")) {
    f.designs.push_back(ParseDesign(d));
    if (!designs.insert(f.designs.back().name).second)
      d.Fail("name", "a design of that name again");
  }
  for (const YamlNode& s : root.Sequence("sets")) {
    f.sets.push_back(ParseSet(s));
    if (!sets.insert(f.sets.back().name).second) s.Fail("name", "a set of that name again");
  }
  CheckNamesKnown(root, f);
  f.required = Names(root, "required");
  for (const YamlNode& s : root.Sequence("studies")) f.studies.push_back(ParseStudy(s, f));
  for (const YamlNode& t : root.Sequence("traces")) f.traces.push_back(ParseTrace(t, f));
  f.modes = Names(root, "modes");
  f.curves = Names(root, "curves");
  f.risk = Names(root, "risk");
  f.dds_set = root.String("dds_set");
  f.Set(f.dds_set);
  for (const YamlNode& p : root.Sequence("profiles")) f.profiles.push_back(ParseProfile(p, f));
  return f;
}

std::string DefaultStudyFile() {
  return std::string(WADC_SOURCE_DIR) + "/scenarios/reproduce/section5.yaml";
}

}  // namespace wadc::cli::reproduce
