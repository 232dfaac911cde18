// PNG figures of results, drawn by the scripts in tools/ with Debian's python3-matplotlib.
#pragma once

#include <string>

namespace wadc::cli {

// frequency.png of a trajectory CSV: the generator-bus frequencies, bus 3 highlighted as in
// the paper's figures. A missing matplotlib is a warning, not an error.
void PlotFrequencies(const std::string& csv, const std::string& png, const std::string& title);

}  // namespace wadc::cli
