// wadc import pst | matpower: a case file from a PST data file or a MATPOWER case, in the
// source's bus numbers (docs/case-import.md).
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/case.hpp"
#include "core/io/case_import.hpp"
#include "core/io/case_writer.hpp"

namespace wadc::cli {
namespace {

// Writes the case only once it loads as the case file it is meant to be.
void WriteImported(ImportedCase imported, const std::string& source, const std::string& name,
                   const std::vector<std::string>& notes, const std::string& out_path) {
  if (!name.empty()) imported.grid.name = name;
  imported.header.insert(imported.header.end(), notes.begin(), notes.end());
  const auto& generators = imported.grid.generators;
  if (std::any_of(generators.begin(), generators.end(),
                  [](const Generator& g) { return !g.has_dynamics; })) {
    imported.notes.push_back("Generators given by their bus alone have no dynamic data:");
    imported.notes.push_back("`wadc import matpower --dynamics PST_FILE.m` completes them.");
  }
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
    std::string source, out, dynamics, name;
    std::vector<std::string> notes;
  };
  auto opts = std::make_shared<Options>();
  const auto common = [opts](CLI::App* sub) {
    sub->add_option("--out", opts->out, "Case file to write")->required();
    sub->add_option("--name", opts->name, "The case's name (default: the source file's)");
    sub->add_option("--note", opts->notes,
                    "A line for the case's header (the data's origin, its licence); repeatable");
  };
  const auto write = [opts](const ImportedCase& imported) {
    WriteImported(imported, opts->source, opts->name, opts->notes, opts->out);
  };

  auto* pst = cmd->add_subcommand("pst", "A PST data file (bus, line, mac_con, exc_con)");
  pst->add_option("FILE", opts->source, "PST data file (.m)")->required()->check(CLI::ExistingFile);
  common(pst);
  pst->callback([opts, write] { write(ImportPstCase(opts->source)); });

  auto* mp = cmd->add_subcommand("matpower", "A MATPOWER case, version 2 (network, power flow)");
  mp->add_option("FILE", opts->source, "MATPOWER case file (.m)")
      ->required()
      ->check(CLI::ExistingFile);
  common(mp);
  mp->add_option("--dynamics", opts->dynamics,
                 "PST data file whose mac_con/exc_con give the machines, by bus")
      ->check(CLI::ExistingFile);
  mp->callback([opts, write] {
    ImportedCase imported = ImportMatpowerCase(opts->source);
    if (!opts->dynamics.empty()) AddPstDynamics(opts->dynamics, &imported);
    write(imported);
  });
}

}  // namespace wadc::cli
