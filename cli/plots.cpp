#include "cli/plots.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>

namespace wadc::cli {
namespace {

std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void PlotFrequencies(const std::string& csv, const std::string& png, const std::string& title) {
  const std::string command = "/usr/bin/python3 " +
                              Quoted(std::string(WADC_TOOLS_DIR) + "/plot_frequencies.py") + " " +
                              Quoted(csv) + " " + Quoted(png) + " --title " + Quoted(title);
  if (std::system(command.c_str()) != 0) {
    spdlog::warn("no plot: '{}' failed (is python3-matplotlib installed?)", command);
  }
}

}  // namespace wadc::cli
