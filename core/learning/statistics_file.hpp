// The statistics of xi' as files: a folder of mean.csv, W.csv, M3.csv and m4.csv (a training
// run's statistics/, or frozen ones given to a training or an evaluation).
#pragma once

#include <string>

#include "core/control/window_cost.hpp"

namespace wadc {

// Writes the four files into `dir`, made if missing.
void SaveStatistics(const std::string& dir, const PerturbationStatistics& s);
// Reads them back; InputError when their sizes disagree.
PerturbationStatistics LoadStatistics(const std::string& dir);

}  // namespace wadc
