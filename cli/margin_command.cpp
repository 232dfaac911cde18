// wadc margin CASE --gain K.csv: the delay margins of a gain (core/analysis/delay_margin.hpp
// on the design model, core/experiments/plant_delay_margin.hpp on the 6th-order plant).
#include <fmt/format.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/experiments/plant_delay_margin.hpp"
#include "core/io/case.hpp"

namespace wadc::cli {
namespace {

using nlohmann::json;

struct MarginRequest {
  std::string case_path;
  std::string gain_path;
  std::string models = "linear,plant";
  double max_delay_s = 1.0;
  std::string work_dir;  // empty: a temporary folder, removed after
  bool as_json = false;
};

// The plant runs' folder: the one asked for, or a temporary one removed with this object.
class WorkFolder {
 public:
  explicit WorkFolder(const std::string& asked)
      : path_(asked.empty() ? std::filesystem::temp_directory_path() /
                                  fmt::format("wadc-margin-{}", ::getpid())
                            : std::filesystem::path(asked)),
        temporary_(asked.empty()) {}
  ~WorkFolder() {
    std::error_code ignored;
    if (temporary_) std::filesystem::remove_all(path_, ignored);
  }
  WorkFolder(const WorkFolder&) = delete;
  WorkFolder& operator=(const WorkFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  bool temporary_;
};

json MarginJson(const DelayMargin& m, int max_steps) {
  json h = nullptr, h_s = nullptr;
  if (m.h_max_steps) {
    h = *m.h_max_steps;
    h_s = std::round(*m.h_max_steps * kControlStepS * 1e10) / 1e10;
  }
  return {{"h_max_steps", h},
          {"h_max_s", h_s},
          {"status", StatusName(m.status)},
          {"text", DescribeMargin(m, max_steps, kControlStepS)}};
}

json ProbeJson(const LinearProbe& p) {
  return {{"h", p.h}, {"stable", p.stable()}, {"unstable_roots", p.unstable_roots}};
}

json ProbeJson(const PlantProbe& p) {
  return {{"h", p.h},
          {"envelope", p.envelope()},
          {"decay", p.decay()},
          {"completed", p.completed},
          {"failure", p.failure},
          {"envelope_first_hz", p.envelopes.first_hz},
          {"envelope_previous_hz", p.envelopes.previous_hz},
          {"envelope_last_hz", p.envelopes.last_hz}};
}

template <class Probe>
json ProbesJson(const std::vector<Probe>& probes) {
  json out = json::array();
  for (const Probe& p : probes) out.push_back(ProbeJson(p));
  return out;
}

// A probe's record to stderr as it is run: a search over the plant takes minutes.
void PrintProbe(const char* model, const json& record) {
  std::string details;
  for (const auto& [key, value] : record.items()) {
    if (key == "h") continue;
    details += (details.empty() ? "" : ", ") + key + " " +
               (value.is_number_float() ? fmt::format("{:.3g}", value.get<double>())
                : value.is_string()     ? value.get<std::string>()
                                        : value.dump());
  }
  fmt::print(stderr, "  {} h = {:.2f} s: {}\n", model, record["h"].get<int>() * kControlStepS,
             details);
}

json LinearMargins(const MarginRequest& r, int max_steps) {
  const Case c = LoadCase(r.case_path);
  const LinearizedCase lc =
      LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, kControlStepS);
  const Eigen::MatrixXd k =
      LoadGain(r.gain_path, static_cast<int>(c.generators.size()), static_cast<int>(c.vscs.size()));
  const LinearDelayMargin m =
      LinearMargin(GainDelaySystem(lc, k), max_steps,
                   [](const LinearProbe& p) { PrintProbe("linear", ProbeJson(p)); });
  json out = MarginJson(m.margin, max_steps);
  out["probes"] = ProbesJson(m.probes);
  return {{"linear", out}};
}

json PlantMarginsJson(const MarginRequest& r, int max_steps, const std::string& work_dir) {
  const PlantDelayMargins m =
      PlantMargins(r.case_path, r.gain_path, max_steps, work_dir,
                   [](const PlantProbe& p) { PrintProbe("plant", ProbeJson(p)); });
  return {{"plant_envelope", MarginJson(m.envelope, max_steps)},
          {"plant_decay", MarginJson(m.decay, max_steps)},
          {"plant_probes", ProbesJson(m.probes)}};
}

// The models asked for, in --models' words.
std::vector<std::string> Models(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string model; std::getline(in, model, ',');) {
    if (model != "linear" && model != "plant") {
      throw InputError("--models: expected linear, plant or linear,plant, got '" + list + "'");
    }
    out.push_back(model);
  }
  return out;
}

void RunMargin(const MarginRequest& r) {
  if (!(r.max_delay_s > 0.0 && r.max_delay_s <= 10.0)) {
    throw InputError("--max-delay: expected a delay in (0, 10] s");
  }
  const int max_steps = static_cast<int>(std::lround(r.max_delay_s / kControlStepS));
  const WorkFolder work(r.work_dir);
  json result = {{"gain", r.gain_path}};
  for (const std::string& model : Models(r.models)) {
    result.update(model == "linear" ? LinearMargins(r, max_steps)
                                    : PlantMarginsJson(r, max_steps, work.path().string()));
  }
  if (r.as_json) {
    std::cout << result.dump(2) << '\n';
    return;
  }
  for (const auto& [name, record] : result.items()) {
    if (record.is_object()) fmt::print("{}: {}\n", name, record["text"].get<std::string>());
  }
}

}  // namespace

void AddMarginCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "margin", "delay margins of a gain: the largest fixed, equal WAMS link delay kept stable");
  static MarginRequest r;
  cmd->add_option("case", r.case_path, "case file (YAML)")->required();
  cmd->add_option("--gain", r.gain_path, "gain K.csv (inputs x 64 states)")->required();
  cmd->add_option("--models", r.models, "linear (the design model), plant (6th order) or both")
      ->capture_default_str();
  cmd->add_option("--max-delay", r.max_delay_s, "search range [0, S], s")->capture_default_str();
  cmd->add_option("--work", r.work_dir,
                  "folder for the plant runs' scenarios (default: a temporary one)");
  cmd->add_flag("--json", r.as_json, "print JSON with every probe");
  cmd->callback([] { RunMargin(r); });
}

}  // namespace wadc::cli
