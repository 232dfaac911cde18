// wadc import pst | matpower: a case file from a PST data file or a MATPOWER case, in the
// source's bus numbers (docs/case-import.md).
#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "cli/commands.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/case.hpp"
#include "core/io/case_import.hpp"
#include "core/io/case_writer.hpp"

namespace wadc::cli {
namespace {

// Writes the case only once it loads as the case file it is meant to be.
void WriteImported(const ImportedCase& imported, const std::string& source,
                   const std::string& out_path) {
  const std::string text = CaseYaml(imported.grid, imported.header, imported.notes);
  const Case c = ParseCase(text, out_path + " (imported from " + source + ")");
  WriteFileAtomically(out_path, text);
  const auto without = std::count_if(c.generators.begin(), c.generators.end(),
                                     [](const Generator& g) { return !g.has_dynamics; });
  fmt::print("wrote {}: {} buses, {} branches, {} generators ({} without dynamic data)\n", out_path,
             c.buses.size(), c.branches.size(), c.generators.size(), without);
}

}  // namespace

void AddImportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("import", "Write a case file from a PST or MATPOWER file");
  cmd->require_subcommand(1);
  struct Options {
    std::string source, out, dynamics;
  };
  auto opts = std::make_shared<Options>();

  auto* pst = cmd->add_subcommand("pst", "A PST data file (bus, line, mac_con, exc_con)");
  pst->add_option("FILE", opts->source, "PST data file (.m)")->required()->check(CLI::ExistingFile);
  pst->add_option("--out", opts->out, "Case file to write")->required();
  pst->callback([opts] { WriteImported(ImportPstCase(opts->source), opts->source, opts->out); });

  auto* mp = cmd->add_subcommand("matpower", "A MATPOWER case, version 2 (network, power flow)");
  mp->add_option("FILE", opts->source, "MATPOWER case file (.m)")
      ->required()
      ->check(CLI::ExistingFile);
  mp->add_option("--out", opts->out, "Case file to write")->required();
  mp->add_option("--dynamics", opts->dynamics,
                 "PST data file whose mac_con/exc_con give the machines, by bus")
      ->check(CLI::ExistingFile);
  mp->callback([opts] {
    ImportedCase imported = ImportMatpowerCase(opts->source);
    if (!opts->dynamics.empty()) AddPstDynamics(opts->dynamics, &imported);
    WriteImported(imported, opts->source, opts->out);
  });
}

}  // namespace wadc::cli
