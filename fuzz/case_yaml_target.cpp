// The case loader (core/io/case.cpp, LoadCase) on any text, and the power flow of what it
// accepts: an input is a case or an InputError naming the file; an accepted case's power
// flow converges to finite numbers or is a SolverError, never NaN. Seed:
// scenarios/cases/ieee68.yaml.
#include "core/analysis/power_flow.hpp"
#include "core/io/case.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = (wadc::fuzz::ScratchDir() / "case.yaml").string();
  wadc::fuzz::WriteInput(file, data, size);
  wadc::Case c;
  if (!wadc::fuzz::LoadsOrRejects(file, false, [&] { c = wadc::LoadCase(file); })) return 0;
  wadc::PowerFlowResult flow;
  if (wadc::fuzz::LoadsOrRejects(file, true, [&] { flow = wadc::SolvePowerFlow(c); })) {
    wadc::fuzz::RequireFinite(flow);
  }
  return 0;
}
