// The PST and MATPOWER importers (core/io/case_import.hpp, `wadc import`) on any text: an
// input is a case or an InputError naming the file; the case written from what they accept
// loads as a case file or is refused naming it, and its power flow is finite or a
// SolverError. Seeds: tests/data/pst/data16m.m, tests/data/matpower/case9.m and case39.m.
#include "core/analysis/power_flow.hpp"
#include "core/io/case.hpp"
#include "core/io/case_import.hpp"
#include "core/io/case_writer.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

void CheckImported(const wadc::ImportedCase& imported, const std::string& file) {
  wadc::Case c;
  const std::string name = file + ".yaml";
  const auto reload = [&] {
    c = wadc::ParseCase(wadc::CaseYaml(imported.grid, imported.header, imported.notes), name);
  };
  if (!wadc::fuzz::LoadsOrRejects(name, false, reload)) return;
  wadc::PowerFlowResult flow;
  if (wadc::fuzz::LoadsOrRejects(name, true, [&] { flow = wadc::SolvePowerFlow(c); })) {
    wadc::fuzz::RequireFinite(flow);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = (wadc::fuzz::ScratchDir() / "source.m").string();
  wadc::fuzz::WriteInput(file, data, size);
  wadc::ImportedCase imported;
  if (wadc::fuzz::LoadsOrRejects(file, false, [&] { imported = wadc::ImportPstCase(file); })) {
    CheckImported(imported, file);
  }
  if (wadc::fuzz::LoadsOrRejects(file, false, [&] { imported = wadc::ImportMatpowerCase(file); })) {
    CheckImported(imported, file);
  }
  return 0;
}
