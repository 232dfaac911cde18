// Cases from the public formats researchers bring: PST (Power System Toolbox) data files and
// MATPOWER case files (version 2). The case keeps the source's bus numbers, so results
// compare bus by bus with the source tool's; nothing the source lacks is invented: a MATPOWER
// generator has no dynamic data until a PST file gives them. docs/case-import.md.
#pragma once

#include <string>
#include <vector>

#include "core/io/case.hpp"

namespace wadc {

struct ImportedCase {
  Case grid;
  std::vector<std::string> header;  // where the data came from, for the case file's top
  std::vector<std::string> notes;   // what the source holds that the case does not
};

// A PST data file: `bus`, `line`, `mac_con` (subtransient machines, converted from the
// machine base to the system base) and `exc_con` (DC1 and simple static exciters); every
// bus in one area (PST gives none); each generator also gets the paper's first-order
// exciter. An InputError names file, line, matrix, row, column and the expectation.
ImportedCase ImportPstCase(const std::string& path);

// A MATPOWER case (version 2): baseMVA, bus, gen, branch (gencost ignored), in-service
// elements only; generators without dynamic data.
ImportedCase ImportMatpowerCase(const std::string& path);

// Gives every generator without dynamic data the machine (and exciter) of `pst_path`'s
// mac_con row at its bus; a generator with no such row is an InputError naming both files.
void AddPstDynamics(const std::string& pst_path, ImportedCase* imported);

// The bus voltages a MATPOWER file records (its Vm, Va columns: a solved power flow in the
// shipped cases), in the file's bus order.
struct RecordedVoltages {
  std::vector<int> bus;
  std::vector<double> vm, va_deg;
};
RecordedVoltages MatpowerRecordedVoltages(const std::string& path);

}  // namespace wadc
