#include "core/experiments/test_sets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "core/analysis/power_flow.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/models/network.hpp"
#include "core/seeding.hpp"

namespace wadc {
namespace {

constexpr int kMaxScenarioSeed = 1000000000;  // the scenario format's seed range
constexpr int kMaxOutageDraws = 1000;         // per scenario, before the set is refused

// One uniform number per link, drawn before any level enters: the pairing across h_max.
std::vector<double> DrawDelayFractions(const Case& grid, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> u;
  for (std::size_t i = 0; i < grid.generators.size(); ++i) u.push_back(unit(rng));
  return u;
}

std::vector<double> DelaysOnSteps(const std::vector<double>& u, const TestSetSpec& spec) {
  std::vector<double> out;
  for (double u_i : u) {
    out.push_back(std::round(u_i * spec.max_delay_s / spec.step_s) * spec.step_s);  // whole steps
  }
  return out;
}

// 1 to 3 distinct lines out, drawn again until the grid stays one island.
std::vector<int> DrawOutages(const Case& grid, std::mt19937_64& rng, int* redraws) {
  std::uniform_int_distribution<int> how_many(1, 3);
  std::uniform_int_distribution<int> branch(0, static_cast<int>(grid.branches.size()) - 1);
  for (int attempt = 0; attempt < kMaxOutageDraws; ++attempt) {
    std::vector<int> out;
    const int n = how_many(rng);
    while (static_cast<int>(out.size()) < n) {
      const int k = branch(rng);
      if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    if (Connected(grid, {out, {}})) return out;
    ++*redraws;
  }
  throw InputError(grid.source_file + ": no outage of 1 to 3 lines keeps the grid connected in " +
                   std::to_string(kMaxOutageDraws) + " draws");
}

// Whether the power flow of the perturbed operating point converges (why not, if not).
std::string PowerFlowFailure(Case grid, const TestScenario& t) {
  for (std::size_t v = 0; v < grid.vscs.size(); ++v) {
    grid.vscs[v].p0 *= 1.0 + t.vsc_power_percent[v] / 100.0;
  }
  for (const Branch& b : t.branches_out) {
    grid.branches.erase(grid.branches.begin() + grid.BranchIndex(b.from, b.to, b.circuit));
  }
  try {
    SolvePowerFlow(grid);
  } catch (const SolverError& e) {
    return e.what();
  }
  return {};
}

void DrawOperatingPoint(const Case& grid, const TestSetSpec& spec, std::mt19937_64& rng,
                        TestSet* set, TestScenario* t) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t v = 0; v < grid.vscs.size(); ++v) {  // the level scales a level-free draw
    t->vsc_power_percent.push_back(spec.vsc_perturbation_percent * (2.0 * unit(rng) - 1.0));
  }
  for (int k : DrawOutages(grid, rng, &set->islanding_redraws)) {
    t->branches_out.push_back(grid.branches[k]);
  }
}

// The numbers `separator`-separated at `digits` significant digits (index.csv's u_i at 17,
// so sets compare exactly).
std::string Listed(const std::vector<double>& v, const char* separator, int digits) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : separator) + fmt::format("{:.{}g}", x, digits);
  return out;
}

std::string Outages(const std::vector<Branch>& branches) {
  std::string out;
  for (const Branch& b : branches) {
    out += (out.empty() ? "" : ", ") +
           fmt::format("{{from: {}, to: {}, circuit: {}}}", b.from, b.to, b.circuit);
  }
  return out;
}

const char* KindName(TestSetSpec::Kind kind) {
  switch (kind) {
    case TestSetSpec::Kind::kDelay:
      return "delay";
    case TestSetSpec::Kind::kOperatingPoint:
      return "operating point";
    case TestSetSpec::Kind::kPacketLoss:
      return "packet loss";
  }
  return "";
}

}  // namespace

TestSet GenerateTestSet(const Case& grid, const TestSetSpec& spec) {
  if (spec.count < 1) throw InputError("test set " + spec.name + ": expected at least 1 scenario");
  TestSet set;
  set.spec = spec;
  for (int n = 0; n < spec.count; ++n) {
    std::mt19937_64 rng(DeriveSeed(spec.seed, static_cast<std::uint64_t>(n)));
    TestScenario t;
    t.name = fmt::format("s{:03d}", n);
    t.seed = static_cast<int>(DeriveSeed(spec.seed ^ 0x5ce7a110ULL, n) % kMaxScenarioSeed);
    t.delay_fractions = DrawDelayFractions(grid, rng);
    t.delays_s = DelaysOnSteps(t.delay_fractions, spec);
    if (spec.kind == TestSetSpec::Kind::kOperatingPoint) {
      DrawOperatingPoint(grid, spec, rng, &set, &t);
      const std::string failure = PowerFlowFailure(grid, t);
      if (!failure.empty()) {
        set.not_converged.push_back(t.name + ": " + failure);
        continue;
      }
    }
    set.scenarios.push_back(std::move(t));
  }
  return set;
}

std::string TestScenarioYaml(const TestSetSpec& spec, const TestScenario& t,
                             const std::string& case_path) {
  std::string y = fmt::format(
      "# Section V test set {} ({}), scenario {}: written by `wadc reproduce` from the set's seed\n"
      "# {}; rerun with `wadc simulate` (add `gain: FILE` for a design, no gain is no WADC).\n",
      spec.name, KindName(spec.kind), t.name, spec.seed);
  y += fmt::format(
      "case: {}\nplant: {{model: 6th, exciters: paper}}\nhorizon_s: {}\nstep_s: {}\nseed: {}\n",
      case_path, spec.horizon_s, spec.step_s, t.seed);
  if (!t.vsc_power_percent.empty() || !t.branches_out.empty()) {
    y += "operating_point:\n";
    if (!t.vsc_power_percent.empty()) {
      y += "  vsc_power_percent: [" + Listed(t.vsc_power_percent, ", ", 10) + "]\n";
    }
    if (!t.branches_out.empty()) y += "  branches_out: [" + Outages(t.branches_out) + "]\n";
  }
  y += "channel:\n  delays_s: [" + Listed(t.delays_s, ", ", 10) + "]\n";
  if (spec.loss_probability > 0.0) {
    y += fmt::format("  loss: {}\n  loss_model: {}\n", spec.loss_probability,
                     spec.slot_losses ? "slot" : "link");
  }
  y += fmt::format(
      "disturbances:\n  - {{type: impulse, channel: exciter, generators: all, amplitude: {}, "
      "random: true, start_s: 0}}\n",
      spec.impulse_amplitude_pu);
  return y;
}

void WriteTestSet(const TestSet& set, const std::string& case_file, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string case_path = std::filesystem::relative(std::filesystem::absolute(case_file),
                                                          std::filesystem::absolute(dir))
                                    .string();
  std::string index =
      "scenario,file,seed,max_delay_s,loss,vsc_power_percent,branches_out,delays_s,delay_u,"
      "excluded\n";
  for (const TestScenario& t : set.scenarios) {
    const std::string file = t.name + ".yaml";
    WriteFileAtomically((std::filesystem::path(dir) / file).string(),
                        TestScenarioYaml(set.spec, t, case_path));
    std::string outages;
    for (const Branch& b : t.branches_out) {
      outages += (outages.empty() ? "" : ";") + fmt::format("{}-{}-{}", b.from, b.to, b.circuit);
    }
    index +=
        fmt::format("{},{},{},{},{},{},{},{},{},\n", t.name, file, t.seed, set.spec.max_delay_s,
                    set.spec.loss_probability, Listed(t.vsc_power_percent, ";", 6), outages,
                    Listed(t.delays_s, ";", 6), Listed(t.delay_fractions, ";", 17));
  }
  for (const std::string& why : set.not_converged) {
    std::string reason = why.substr(why.find(':') + 2);
    std::replace(reason.begin(), reason.end(), ',', ';');
    index += fmt::format("{},,,,,,,,,power flow did not converge: {}\n",
                         why.substr(0, why.find(':')), reason);
  }
  WriteFileAtomically((std::filesystem::path(dir) / "index.csv").string(), index);
  const nlohmann::json summary = {{"name", set.spec.name},
                                  {"kind", KindName(set.spec.kind)},
                                  {"seed", set.spec.seed},
                                  {"drawn", set.spec.count},
                                  {"scenarios", set.scenarios.size()},
                                  {"max_delay_s", set.spec.max_delay_s},
                                  {"vsc_perturbation_percent", set.spec.vsc_perturbation_percent},
                                  {"loss_probability", set.spec.loss_probability},
                                  {"loss_model", set.spec.slot_losses ? "slot" : "link"},
                                  {"islanding_redraws", set.islanding_redraws},
                                  {"power_flow_not_converged", set.not_converged}};
  WriteFileAtomically((std::filesystem::path(dir) / "set.json").string(), summary.dump(2) + "\n");
}

}  // namespace wadc
