// The scenario loader as every process and `wadc simulate` call it (comm::LoadRunScenario:
// the scenario, its case, gain and WAMS link profiles, the power flow) on any text. The
// input is written beside links to the shipped cases/, gains/, qos/ and train/, so that the
// seeds' relative paths (scenarios/launch/*.yaml, scenarios/simulate/*.yaml) resolve. An
// input is a scenario whose numbers are finite, an InputError naming the file, or a
// SolverError (a power flow that does not converge).
#include <filesystem>

#include "comm/wams_profiles.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;

// scratch/{cases,gains,qos,train} -> the shipped folders; the input at scratch/in/.
std::string InputFile() {
  static const std::string file = [] {
    const fs::path root = wadc::fuzz::ScratchDir();
    for (const char* shipped : {"cases", "gains", "qos", "train"}) {
      if (!fs::exists(root / shipped))
        fs::create_directory_symlink(fs::path(WADC_SCENARIOS_DIR) / shipped, root / shipped);
    }
    fs::create_directories(root / "in");
    return (root / "in" / "scenario.yaml").string();
  }();
  return file;
}

void RequireFinite(const wadc::Scenario& s) {
  wadc::fuzz::RequireFinite(s.horizon_s, "horizon_s");
  wadc::fuzz::RequireFinite(s.step_s, "step_s");
  wadc::fuzz::RequireFinite(s.power_flow);
  if (!s.gain.allFinite())
    wadc::fuzz::Finding("the gain has a non-finite entry after a successful load");
  const wadc::ChannelModel links = wadc::ScenarioLinks(s);
  for (double p : links.loss_probability) wadc::fuzz::RequireFinite(p, "a link's loss");
  for (int h : links.delay_steps) {
    if (h < 0) wadc::fuzz::Finding("a negative link delay after a successful load");
  }
  for (double v : s.vsc_power_percent)
    wadc::fuzz::RequireFinite(v, "operating_point.vsc_power_percent");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = InputFile();
  wadc::fuzz::WriteInput(file, data, size);
  wadc::Scenario s;
  if (wadc::fuzz::LoadsOrRejects(file, true, [&] { s = wadc::comm::LoadRunScenario(file); }))
    RequireFinite(s);
  return 0;
}
