#include "scenario_worker/run_wire.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.hpp"

namespace wadc::scenario_worker {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string CaseFileOf(const std::string& scenario_file) {
  const YAML::Node n = YAML::LoadFile(scenario_file);
  if (!n["case"]) throw InputError(scenario_file + ": case: missing");
  const fs::path c = n["case"].as<std::string>();
  return c.is_absolute() ? c.string() : (fs::path(scenario_file).parent_path() / c).string();
}

// Every scalar keeps its text, so the worker parses the numbers the sweep's file holds.
std::string WithCase(const std::string& scenario_yaml, const std::string& case_file) {
  YAML::Node n = YAML::Load(scenario_yaml);
  n["case"] = case_file;
  return YAML::Dump(n) + "\n";
}

msg::ScenarioRunRequest RequestOf(const SweepRun& run, const std::string& scenario_yaml,
                                  std::uint32_t case_id, double r, int watched_generator) {
  const DesignUnderTest& d = *run.design;
  msg::ScenarioRunRequest m;
  m.label(run.label);
  m.scenario_yaml(scenario_yaml);
  m.case_id(case_id);
  m.design(d.name);
  m.gain_file(d.gain_file);
  m.gain_rows(static_cast<std::uint16_t>(d.gain.rows()));
  m.gain(std::vector<double>(d.gain.data(), d.gain.data() + d.gain.size()));
  m.delay_compensator(d.compensator.has_value());
  m.compensator_max_relative_error(d.compensator ? d.compensator->max_relative_error : 0.0);
  m.compensator_seed(d.compensator ? d.compensator->seed : 0);
  m.r(r);
  m.watched_generator(static_cast<std::int16_t>(watched_generator));
  return m;
}

DesignUnderTest DesignOf(const msg::ScenarioRunRequest& r) {
  DesignUnderTest d{r.design(), r.gain_file(), Eigen::MatrixXd(), std::nullopt};
  const Eigen::Index rows = r.gain_rows(), size = static_cast<Eigen::Index>(r.gain().size());
  if ((rows == 0) != (size == 0) || (rows > 0 && size % rows != 0)) {
    throw InputError("request " + std::to_string(r.request()) + " (" + r.label() + "): a gain of " +
                     std::to_string(size) + " entries in " + std::to_string(rows) + " rows");
  }
  if (rows > 0) d.gain = Eigen::Map<const Eigen::MatrixXd>(r.gain().data(), rows, size / rows);
  if (r.delay_compensator()) {
    d.compensator = DelayCompensatorSpec{r.compensator_max_relative_error(), r.compensator_seed()};
  }
  return d;
}

namespace {

// The measures' doubles and the result fields that carry them: one list for both ways, so
// that none is left out of one.
using WireDouble = double& (msg::ScenarioRunResult::*)();
const std::pair<double RunMeasures::*, WireDouble> kDoubles[] = {
    {&RunMeasures::reached_s, &msg::ScenarioRunResult::reached_s},
    {&RunMeasures::state_cost, &msg::ScenarioRunResult::state_cost},
    {&RunMeasures::input_cost, &msg::ScenarioRunResult::input_cost},
    {&RunMeasures::msfd_coi_hz2, &msg::ScenarioRunResult::msfd_coi_hz2},
    {&RunMeasures::msfd_bus_hz2, &msg::ScenarioRunResult::msfd_bus_hz2},
    {&RunMeasures::peak_coi_hz, &msg::ScenarioRunResult::peak_coi_hz},
    {&RunMeasures::peak_bus_hz, &msg::ScenarioRunResult::peak_bus_hz},
    {&RunMeasures::swing_peak_bus_hz, &msg::ScenarioRunResult::swing_peak_bus_hz},
    {&RunMeasures::settling_bus_s, &msg::ScenarioRunResult::settling_bus_s},
    {&RunMeasures::seen_freq_hz, &msg::ScenarioRunResult::seen_freq_hz},
    {&RunMeasures::seen_damping, &msg::ScenarioRunResult::seen_damping},
    {&RunMeasures::wall_s, &msg::ScenarioRunResult::wall_s}};

}  // namespace

msg::ScenarioRunResult ResultOf(const msg::ScenarioRunRequest& r, const std::string& worker,
                                const RunMeasures& m) {
  msg::ScenarioRunResult out;
  out.request(r.request());
  out.worker(worker);
  out.completed(m.completed);
  out.lost_synchronism(m.lost_synchronism);
  for (const auto& [measure, wire] : kDoubles) (out.*wire)() = m.*measure;
  return out;
}

msg::ScenarioRunResult FailureOf(const msg::ScenarioRunRequest& r, const std::string& worker,
                                 const std::string& error, bool input_error) {
  msg::ScenarioRunResult out;
  out.request(r.request());
  out.worker(worker);
  out.error(error);
  out.input_error(input_error);
  return out;
}

RunMeasures MeasuresOf(const msg::ScenarioRunResult& r) {
  msg::ScenarioRunResult wire = r;  // the fields' accessors that give references are not const
  RunMeasures m;
  m.completed = r.completed();
  m.lost_synchronism = r.lost_synchronism();
  for (const auto& [measure, field] : kDoubles) m.*measure = (wire.*field)();
  return m;
}

}  // namespace wadc::scenario_worker
