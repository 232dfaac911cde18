// Results are written whole or not at all: a reader (or a resumed run) never sees half a file.
#pragma once

#include <string>

namespace wadc {

// Writes `text` to path.tmp, then renames it over `path` (atomic on one file system).
// Throws InputError naming the path when it cannot.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace wadc
