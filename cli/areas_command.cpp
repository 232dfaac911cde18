// wadc areas: the case's generators grouped by slow coherency, the tie lines between the
// groups, and (with --out) the case with the groups as its areas and their WAMS graph.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/analysis/coherency.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/case.hpp"
#include "core/io/case_writer.hpp"

namespace wadc::cli {
namespace {

void PrintGroups(const Case& c, const CoherentGroups& groups) {
  for (int k = 0; k < groups.num_groups(); ++k) {
    std::string members;
    int buses = 0;
    for (int g = 0; g < static_cast<int>(c.generators.size()); ++g) {
      if (groups.group_of_generator[g] == k) members += " " + c.generators[g].id;
    }
    for (int b : groups.group_of_bus) buses += b == k;
    fmt::print("group {} (reference {}): {} buses;{}\n", k + 1,
               c.generators[groups.reference[k]].id, buses, members);
  }
  fmt::print("slow modes (Hz, classical machines, no damping):");
  for (int k = 0; k < groups.num_groups(); ++k) fmt::print(" {:.3f}", groups.slow_mode_hz(k));
  fmt::print("\n");
  fmt::print("tie lines:");
  for (int i : groups.tie_lines) {
    const Branch& br = c.branches[i];
    fmt::print(" {}-{}{}", br.from, br.to, br.circuit > 1 ? fmt::format("({})", br.circuit) : "");
  }
  fmt::print("\n");
}

// The comment lines at the top of a file, without their '#': where its data came from.
std::vector<std::string> LeadingComments(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line) && !line.empty() && line[0] == '#') {
    const std::size_t text = line.find_first_not_of(' ', 1);
    lines.push_back(text == std::string::npos ? "" : line.substr(text));
  }
  return lines;
}

void RunAreas(const std::string& case_path, int num_groups, const std::string& out_path) {
  const Case c = LoadCase(case_path);
  const CoherentGroups groups = SlowCoherency(c, SolvePowerFlow(c), num_groups);
  PrintGroups(c, groups);
  if (c.areas.size() > 1) {
    fmt::print("{} of {} generators in the group matched to their area of the case\n",
               GeneratorsInMatchingArea(c, groups), c.generators.size());
  }
  if (out_path.empty()) return;
  const std::string source = std::filesystem::path(case_path).filename().string();
  std::vector<std::string> header = LeadingComments(case_path);
  header.insert(header.end(),
                {"",
                 fmt::format("Areas by slow coherency: `wadc areas {} --groups {}` (areas: the",
                             source, num_groups),
                 "coherent groups; communication: the groups that share a tie line)."});
  const std::string text = CaseYaml(WithCoherentAreas(c, groups), header);
  ParseCase(text, out_path);
  WriteFileAtomically(out_path, text);
  fmt::print("wrote {}\n", out_path);
}

}  // namespace

void AddAreasCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("areas", "Group the generators by slow coherency");
  struct Options {
    std::string case_path, out;
    int groups = 0;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("CASE", opts->case_path, "Case file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--groups", opts->groups, "Number of coherent groups")->required();
  cmd->add_option("--out", opts->out, "Write the case with the groups as its areas");
  cmd->callback([opts] { RunAreas(opts->case_path, opts->groups, opts->out); });
}

}  // namespace wadc::cli
