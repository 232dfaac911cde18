#include "comm/wams_profiles.hpp"

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLParser.h>
#include <fastrtps/xmlparser/XMLTree.h>

#include <fmt/format.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"

namespace wadc::comm {
namespace {

using eprosima::fastrtps::PublisherAttributes;
namespace xml = eprosima::fastrtps::xmlparser;

// Every data_writer profile of the file, by name. XMLParser::loadXML parses without
// registering anything, so a process may read several files.
std::map<std::string, PublisherAttributes> WriterProfiles(const std::string& file) {
  xml::up_base_node_t root;
  if (xml::XMLParser::loadXML(file, root) != xml::XMLP_ret::XML_OK || !root) {
    throw InputError(file +
                     ": not a Fast DDS XML profile file that parses (Fast DDS says why "
                     "above)");
  }
  std::map<std::string, PublisherAttributes> profiles;
  const auto visit = [&profiles](auto&& self, xml::BaseNode* node) -> void {
    if (node->getType() == xml::NodeType::PUBLISHER) {
      auto* data = dynamic_cast<xml::DataNode<PublisherAttributes>*>(node);
      const auto& attributes = data->getAttributes();
      const auto name = attributes.find("profile_name");
      if (name != attributes.end()) profiles.emplace(name->second, *data->get());
    }
    for (auto& child : node->getChildren()) self(self, child.get());
  };
  visit(visit, root.get());
  return profiles;
}

class LinkProfile {
 public:
  LinkProfile(std::string file, std::string name, const PublisherAttributes& a)
      : file_(std::move(file)), name_(std::move(name)), attributes_(a) {}

  LinkSpec Spec() const {
    const auto& budget = attributes_.qos.m_latencyBudget.duration;
    const double bound_s = budget.seconds + budget.nanosec * 1e-9;
    if (!(bound_s >= 0.0 && bound_s <= kMaxLinkDelayS)) {
      Fail("qos.latencyBudget", fmt::format("expected a delay in [0, {:g}] s, got {}",
                                            kMaxLinkDelayS, std::to_string(bound_s)));
    }
    const std::string delay = Property("wadc.channel.delay", "fixed");
    LinkSpec spec;
    spec.max_delay_s = bound_s;
    if (delay == "fixed") {
      spec.min_delay_s = bound_s;
    } else if (delay == "uniform") {
      spec.min_delay_s = Number("wadc.channel.delay_min_s", 0.0);
      if (!(spec.min_delay_s >= 0.0 && spec.min_delay_s <= bound_s)) {
        Fail("wadc.channel.delay_min_s", "expected a delay in [0, latencyBudget]");
      }
    } else {
      Fail("wadc.channel.delay", "expected fixed or uniform, got '" + delay + "'");
    }
    spec.loss_probability = Number("wadc.channel.loss", 0.0);
    if (!(spec.loss_probability >= 0.0 && spec.loss_probability < 1.0)) {
      Fail("wadc.channel.loss", "expected a probability in [0, 1)");
    }
    return spec;
  }

  std::uint64_t Seed() const {
    const double seed = Number("wadc.channel.seed", 1.0);
    if (!(seed >= 0.0 && seed == std::floor(seed) && seed < 9.007199254740992e15)) {
      Fail("wadc.channel.seed", "expected a non-negative integer");
    }
    return static_cast<std::uint64_t>(seed);
  }

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(file_ + ": data_writer profile '" + name_ + "': " + field + ": " + message);
  }

 private:
  std::string Property(const std::string& key, const std::string& fallback) const {
    for (const auto& p : attributes_.properties.properties()) {
      if (p.name() == key) return p.value();
    }
    return fallback;
  }

  double Number(const std::string& key, double fallback) const {
    const std::string text = Property(key, "");
    if (text.empty()) return fallback;
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(value)) {
      Fail(key, "expected a number, got '" + text + "'");
    }
    return value;
  }

  std::string file_;
  std::string name_;
  const PublisherAttributes& attributes_;
};

}  // namespace

std::string WamsProfileFor(const std::string& generator_id, const std::vector<std::string>& names) {
  const std::string own = std::string(kWamsProfile) + "/" + generator_id;
  return std::find(names.begin(), names.end(), own) != names.end() ? own : kWamsProfile;
}

WamsProfiles ReadWamsProfiles(const std::string& xml_file, const Case& c) {
  const auto profiles = WriterProfiles(xml_file);
  std::vector<std::string> names;
  const std::string prefix = std::string(kWamsProfile) + "/";
  for (const auto& [name, attributes] : profiles) {
    names.push_back(name);
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string id = name.substr(prefix.size());
    const bool known = std::any_of(c.generators.begin(), c.generators.end(),
                                   [&id](const Generator& g) { return g.id == id; });
    if (!known) {
      throw InputError(xml_file + ": data_writer profile '" + name + "': the link names no " +
                       "generator of the case (" + c.name + "): expected " + prefix + "<id>, " +
                       "with id one of the case's generators");
    }
  }
  WamsProfiles out;
  bool have_seed = false;
  for (const Generator& g : c.generators) {
    const std::string name = WamsProfileFor(g.id, names);
    const auto found = profiles.find(name);
    if (found == profiles.end()) {
      throw InputError(xml_file + ": no data_writer profile '" + kWamsProfile + "' (or '" + prefix +
                       g.id + "') for the link of generator " + g.id);
    }
    const LinkProfile link(xml_file, name, found->second);
    out.links.push_back(link.Spec());
    out.profile_names.push_back(name);
    const std::uint64_t seed = link.Seed();
    if (have_seed && seed != out.seed) {
      link.Fail("wadc.channel.seed", "every link of a file must have the same seed (" +
                                         std::to_string(out.seed) + " elsewhere)");
    }
    out.seed = seed;
    have_seed = true;
  }
  return out;
}

void ResolveChannelProfiles(Scenario* s) {
  if (s->channel.qos_file.empty()) return;
  try {
    const WamsProfiles p = ReadWamsProfiles(s->channel.qos_file, s->grid);
    s->channel.links = p.links;
    s->channel.seed = p.seed;
  } catch (const InputError& e) {
    throw InputError(s->file + ": channel.qos: " + e.what());
  }
}

std::string ProfileFileOr(const std::string& file, const std::string& shipped) {
  return file.empty() ? std::string(WADC_QOS_DIR) + "/" + shipped : file;
}

std::string LinkProfileFile(const Scenario& s) {
  return ProfileFileOr(s.channel.qos_file, "wams-ideal.xml");
}

std::vector<std::string> RunProfileFiles(const Scenario& s) {
  return {ProfileFileOr(s.launch.participant_file, "participant-loopback.xml"),
          ProfileFileOr(s.launch.topics_file, "topics.xml"), LinkProfileFile(s)};
}

Scenario LoadRunScenario(const std::string& path) {
  Scenario s = LoadScenario(path);
  ResolveChannelProfiles(&s);
  return s;
}

void WriteFixedDelayProfiles(const std::string& base, const Case& c,
                             const std::vector<double>& delays_s, const std::string& out) {
  if (delays_s.size() != c.generators.size()) {
    throw InputError(out + ": expected one delay per SG of " + c.source_file);
  }
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(base.c_str()) != tinyxml2::XML_SUCCESS) throw InputError(base + ": not XML");
  tinyxml2::XMLElement* profiles =
      doc.RootElement() ? doc.RootElement()->FirstChildElement("profiles") : nullptr;
  tinyxml2::XMLElement* writer = profiles ? profiles->FirstChildElement("data_writer") : nullptr;
  while (writer && std::string(writer->Attribute("profile_name") ? writer->Attribute("profile_name")
                                                                 : "") != kWamsProfile) {
    writer = writer->NextSiblingElement("data_writer");
  }
  if (!writer)
    throw InputError(base + ": no data_writer profile '" + std::string(kWamsProfile) + "'");
  for (std::size_t i = 0; i < delays_s.size(); ++i) {
    auto* link = writer->DeepClone(&doc)->ToElement();
    link->SetAttribute("profile_name",
                       (std::string(kWamsProfile) + "/" + c.generators[i].id).c_str());
    tinyxml2::XMLElement* duration =
        link->FirstChildElement("qos")
            ? link->FirstChildElement("qos")->FirstChildElement("latencyBudget")
            : nullptr;
    duration = duration ? duration->FirstChildElement("duration") : nullptr;
    if (!duration || !duration->FirstChildElement("sec") ||
        !duration->FirstChildElement("nanosec")) {
      throw InputError(base + ": profile '" + std::string(kWamsProfile) +
                       "' has no latencyBudget duration");
    }
    const double whole = std::floor(delays_s[i]);
    duration->FirstChildElement("sec")->SetText(static_cast<long>(whole));
    duration->FirstChildElement("nanosec")->SetText(std::lround((delays_s[i] - whole) * 1e9));
    tinyxml2::XMLElement* properties = link->FirstChildElement("propertiesPolicy");
    properties = properties ? properties->FirstChildElement("properties") : nullptr;
    for (auto* p = properties ? properties->FirstChildElement("property") : nullptr; p;
         p = p->NextSiblingElement("property")) {
      const tinyxml2::XMLElement* name = p->FirstChildElement("name");
      tinyxml2::XMLElement* value = p->FirstChildElement("value");
      if (name && value && name->GetText() &&
          std::string(name->GetText()) == "wadc.channel.delay") {
        value->SetText("fixed");
      }
    }
    profiles->InsertEndChild(link);
  }
  if (doc.SaveFile(out.c_str()) != tinyxml2::XML_SUCCESS) throw InputError(out + ": cannot write");
}

}  // namespace wadc::comm
