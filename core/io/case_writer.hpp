// The case file's text for a case (the format LoadCase reads, docs/case-import.md): what
// `wadc import` writes. Numbers are written in the shortest form that reads back to the
// same double, so LoadCase(text) gives back the case field for field.
#pragma once

#include <string>
#include <vector>

#include "core/io/case.hpp"

namespace wadc {

// `header` lines become `# ` comments at the top (where the data came from, its licence),
// then `notes` (what the source holds that the case does not): one block, which `wadc areas`
// carries over to the case it writes.
std::string CaseYaml(const Case& c, const std::vector<std::string>& header,
                     const std::vector<std::string>& notes = {});

}  // namespace wadc
