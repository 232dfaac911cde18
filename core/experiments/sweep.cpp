#include "core/experiments/sweep.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/parallel.hpp"
#include "core/simulation/scenario.hpp"

namespace wadc {

const char* const kSweepColumns =
    "study,set,level,scenario,design,completed,lost_synchronism,reached_s,state_cost,input_cost,"
    "objective,msfd_coi_hz2,msfd_bus3_hz2,peak_coi_hz,peak_bus3_hz,swing_peak_bus3_hz,settling_"
    "bus3_s,seen_freq_hz,seen_damping,wall_s";

namespace {

std::string Key(const std::string& set, const std::string& scenario, const std::string& design) {
  return set + "/" + scenario + "/" + design;
}

std::string Row(const SweepJob& job, const std::string& design, const RunMeasures& m) {
  const auto number = [](double x) {
    return std::isfinite(x) ? fmt::format("{:.10g}", x) : std::string();
  };
  return fmt::format(
      "{},{},{},{},{},{:d},{:d},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f}\n", job.study, job.set,
      job.level, job.scenario, design, m.completed, m.lost_synchronism, number(m.reached_s),
      number(m.state_cost), number(m.input_cost), number(m.objective()), number(m.msfd_coi_hz2),
      number(m.msfd_bus_hz2), number(m.peak_coi_hz), number(m.peak_bus_hz),
      number(m.swing_peak_bus_hz), std::isinf(m.settling_bus_s) ? "inf" : number(m.settling_bus_s),
      number(m.seen_freq_hz), number(m.seen_damping), m.wall_s);
}

int Fields(const std::string& line) {
  return static_cast<int>(std::count(line.begin(), line.end(), ',')) + 1;
}

// The rows a killed run already wrote, or a finished table holds, by key; a line cut short
// by a kill is dropped, and so is a table's header.
std::map<std::string, std::string> Resumed(const std::string& file) {
  std::map<std::string, std::string> rows;
  std::ifstream in(file);
  std::string line;
  const int columns = Fields(kSweepColumns);
  while (std::getline(in, line)) {
    if (in.eof() || Fields(line) != columns) continue;  // no newline: torn by a kill
    if (line == kSweepColumns) continue;
    std::istringstream fields(line);
    std::string study, set, level, scenario, design;
    std::getline(fields, study, ',');
    std::getline(fields, set, ',');
    std::getline(fields, level, ',');
    std::getline(fields, scenario, ',');
    std::getline(fields, design, ',');
    rows[Key(set, scenario, design)] = line + "\n";
  }
  return rows;
}

}  // namespace

RunsFn InProcessRuns(int threads) {
  return [threads](const std::vector<SweepRun>& runs, double r, int watched_generator,
                   const RunDone& done) {
    std::mutex mutex;
    ParallelFor(static_cast<int>(runs.size()), threads, [&](int n) {
      const RunMeasures m =
          RunDesign(LoadScenario(runs[n].scenario_file), *runs[n].design, r, watched_generator);
      std::lock_guard<std::mutex> lock(mutex);
      done(n, m);
    });
  };
}

int RunSweep(const std::vector<SweepJob>& jobs, const std::vector<DesignUnderTest>& designs,
             const SweepOptions& options, const std::string& csv) {
  const std::string partial = csv + ".partial";
  // A finished table's runs stand: a study given more designs or scenarios runs only those.
  std::map<std::string, std::string> rows = Resumed(csv);
  rows.merge(Resumed(partial));
  const int resumed = static_cast<int>(rows.size());
  {  // rewrite the partial file without a torn line, then append to it
    std::string kept;
    for (const auto& [key, row] : rows) kept += row;
    WriteFileAtomically(partial, kept);
  }
  std::vector<int> todo;
  std::vector<SweepRun> runs;
  for (int j = 0; j < static_cast<int>(jobs.size()); ++j) {
    const SweepJob& job = jobs[j];
    const DesignUnderTest& design = designs.at(job.design);
    if (rows.count(Key(job.set, job.scenario, design.name))) continue;
    todo.push_back(j);
    runs.push_back({job.set + "/" + job.scenario + " " + design.name, job.scenario_file, &design});
  }
  if (runs.empty() && std::filesystem::exists(csv)) {
    std::filesystem::remove(partial);
    return 0;  // finished before
  }
  std::ofstream append(partial, std::ios::app);
  if (!append) throw InputError(partial + ": cannot append");
  int done = resumed;
  const RunsFn run_all = options.runs ? options.runs : InProcessRuns(options.threads);
  run_all(runs, options.r, options.watched_generator, [&](int n, const RunMeasures& m) {
    const SweepJob& job = jobs[todo[n]];
    const std::string row = Row(job, runs[n].design->name, m);
    append << row << std::flush;
    rows[Key(job.set, job.scenario, runs[n].design->name)] = row;
    ++done;
    if (options.progress) options.progress(done, static_cast<int>(jobs.size()), resumed);
  });
  append.close();
  std::string table = std::string(kSweepColumns) + "\n";
  for (const SweepJob& job : jobs)
    table += rows.at(Key(job.set, job.scenario, designs.at(job.design).name));
  WriteFileAtomically(csv, table);
  std::filesystem::remove(partial);
  return static_cast<int>(todo.size());
}

}  // namespace wadc
