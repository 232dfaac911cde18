// wadc export RUN.db3 --out DIR: one CSV per recorded topic (docs/record-replay.md), a row
// per sample: when it was received and sent, its writer, then its decoded fields; a
// sequence is one cell, its elements separated by spaces.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "cli/commands.hpp"
#include "cli/recording.hpp"
#include "comm/raw_samples.hpp"
#include "core/error.hpp"

namespace wadc::cli {
namespace {

// One sample's cells, named.
class Row {
 public:
  template <class T>
  Row& operator()(const char* name, const T& value) {
    names_.push_back(name);
    cells_.push_back(Cell(value));
    return *this;
  }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& cells() const { return cells_; }

 private:
  static std::string Cell(double v) { return fmt::format("{:.17g}", v); }
  static std::string Cell(bool v) { return v ? "1" : "0"; }
  static std::string Cell(const std::string& v) {  // quoted: text may hold commas, newlines
    std::string out = "\"";
    for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  }
  template <class T>
  static std::string Cell(const std::vector<T>& v) {
    std::string out;
    for (const T& x : v) out += (out.empty() ? "" : " ") + Cell(x);
    return out;
  }
  template <class T>
  static std::string Cell(const T& v) {  // integers and enums
    return std::to_string(static_cast<long long>(v));
  }
  std::vector<std::string> names_;
  std::vector<std::string> cells_;
};

void Fields(const msg::PlantMeasurement& m, Row& r) {
  r("step", m.step())("time_s", m.time_s())("wadc_state", m.wadc_state())("bus_frequency_hz",
                                                                          m.bus_frequency_hz());
}
void Fields(const msg::PmuFrame& m, Row& r) {
  r("stream", m.stream())("area", m.area())("step", m.step())("source_time_s", m.source_time_s())(
      "generators", m.generators())("state", m.state())("bus_frequency_hz", m.bus_frequency_hz())(
      "valid", m.valid())("wall_time_s", m.wall_time_s());
}
void Fields(const msg::CommandFrame& m, Row& r) {
  r("control_node", m.control_node())("step", m.step())("value", m.value())(
      "oldest_sample_age_s", m.oldest_sample_age_s());
}
void Fields(const msg::Policy& m, Row& r) {
  r("control_node", m.control_node())("version", m.version())("gain_row", m.gain_row());
}
void Fields(const msg::SimClock& m, Row& r) {
  r("phase", m.phase())("step", m.step())("time_s", m.time_s())("reason", m.reason());
}
void Fields(const msg::AgentStatus& m, Row& r) {
  r("agent", m.agent())("role", m.role())("state", m.state())("policy_version", m.policy_version())(
      "message", m.message());
}
void Fields(const msg::AgentReport& m, Row& r) { r("agent", m.agent())("json", m.json()); }
void Fields(const msg::TrainingSetup& m, Row& r) {
  r("trainer", m.trainer())("scenario_fnv1a64", m.scenario_fnv1a64())("states", m.states())(
      "xi_mean", m.xi_mean())("xi_w", m.xi_w())("xi_m3", m.xi_m3())("xi_m4", m.xi_m4());
}
void Fields(const msg::RolloutRequest& m, Row& r) {
  r("request", m.request())("worker", m.worker())("iteration", m.iteration())("seed", m.seed())(
      "rows", m.rows())("gain", m.gain());
}
void Fields(const msg::RolloutResult& m, Row& r) {
  r("request", m.request())("worker", m.worker())("state_cost", m.state_cost())(
      "input_cost", m.input_cost())("risk_form", m.risk_form())("diverged", m.diverged())(
      "risk", m.risk())("lambda", m.lambda())("lagrangian", m.lagrangian());
}
void Fields(const msg::SweepCase& m, Row& r) {
  r("case_id", m.case_id())("case_yaml", m.case_yaml());
}
void Fields(const msg::ScenarioRunRequest& m, Row& r) {
  r("request", m.request())("worker", m.worker())("label", m.label())(
      "scenario_yaml", m.scenario_yaml())("case_id", m.case_id())("design", m.design())(
      "gain_file", m.gain_file())("gain_rows", m.gain_rows())("gain", m.gain())(
      "delay_compensator", m.delay_compensator())("compensator_max_relative_error",
                                                  m.compensator_max_relative_error())(
      "compensator_seed", m.compensator_seed())("r", m.r())("watched_generator",
                                                            m.watched_generator());
}
void Fields(const msg::ScenarioRunResult& m, Row& r) {
  r("request", m.request())("worker", m.worker())("error", m.error())(
      "input_error", m.input_error())("completed", m.completed())(
      "lost_synchronism", m.lost_synchronism())("reached_s", m.reached_s())(
      "state_cost", m.state_cost())("input_cost", m.input_cost())("msfd_coi_hz2", m.msfd_coi_hz2())(
      "msfd_bus_hz2", m.msfd_bus_hz2())("peak_coi_hz", m.peak_coi_hz())(
      "peak_bus_hz", m.peak_bus_hz())("swing_peak_bus_hz", m.swing_peak_bus_hz())(
      "settling_bus_s", m.settling_bus_s())("seen_freq_hz", m.seen_freq_hz())(
      "seen_damping", m.seen_damping())("wall_s", m.wall_s());
}

// The decoded fields of a payload of wire type `type_name` into `row`; false when the
// payload does not decode.
bool DecodeFields(const std::string& type_name, const std::vector<unsigned char>& cdr, Row* row) {
  bool decoded = false;
  comm::ForEachWireType([&]<class Type>() {
    if (Type().getName() != type_name) return;
    typename Type::type m;
    decoded = comm::DecodeWith<Type>(cdr, &m);
    if (decoded) Fields(m, *row);
  });
  return decoded;
}

// "wadc/wams/pmu/area-1" -> "wadc_wams_pmu_area-1.csv".
std::string CsvName(std::string topic) {
  for (char& c : topic) c = c == '/' ? '_' : c;
  return topic + ".csv";
}

void WriteLine(std::ofstream& out, const std::vector<std::string>& cells) {
  for (std::size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
  out << "\n";
}

void Export(const std::string& recording_path, const std::string& out_dir) {
  const Recording recording(recording_path);
  std::filesystem::create_directories(out_dir);
  std::map<int, std::ofstream> files;
  std::map<int, long> rows;
  recording.ForEachMessage([&](const RecordedMessage& m) {
    const RecordedTopic& t = recording.topic(m.topic_id);
    Row row;
    row("reception_time_ns", m.sample.reception_time_ns)("source_time_ns", m.sample.source_time_ns)(
        "writer_guid", m.sample.writer_guid);
    if (!DecodeFields(t.type, m.sample.cdr, &row)) {
      throw InputError(recording_path + ": a sample of " + t.name + " that " + t.type +
                       " does not decode; expected a wadc recording");
    }
    auto [file, fresh] = files.try_emplace(m.topic_id);
    if (fresh) {
      const std::string path = (std::filesystem::path(out_dir) / CsvName(t.name)).string();
      file->second.open(path);
      if (!file->second) throw InputError(path + ": cannot write");
      WriteLine(file->second, row.names());
    }
    WriteLine(file->second, row.cells());
    ++rows[m.topic_id];
  });
  for (const auto& [id, n] : rows) {
    fmt::print("export: {}: {} rows\n", CsvName(recording.topic(id).name), n);
  }
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "write a recording's topics as CSV, fields decoded");
  static std::string recording, out;
  cmd->add_option("recording", recording, "RUN.db3 of `wadc record`")->required();
  cmd->add_option("--out", out, "folder for one CSV per topic")->required();
  cmd->callback([] { Export(recording, out); });
}

}  // namespace wadc::cli
