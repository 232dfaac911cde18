// curve.csv of an SGDmax run: a row per iteration (L, R0, Rc, lambda, |G|, ... at the
// iterate and in expectation), appended as the run goes, so that a resumed run keeps the
// rows before its checkpoint.
#pragma once

#include <filesystem>
#include <string>

#include "core/learning/sgdmax.hpp"

namespace wadc {

// Writes a fresh curve.csv: its header alone.
void StartCurve(const std::filesystem::path& curve);

// Keeps the rows of iterations < `keep` (a resumed run rewrites what came after), dropping a
// row a kill tore.
void TruncateCurve(const std::filesystem::path& curve, long keep);

// The row of one iteration, without its line end.
std::string CurveRow(const IterationRecord& r);

}  // namespace wadc
