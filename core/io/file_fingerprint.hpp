// A fingerprint of files' bytes, to tell whether two processes loaded the same inputs.
#pragma once

#include <string>
#include <vector>

namespace wadc {

// FNV-1a 64 (hex) of the files' bytes in turn: identifies a case (a gain's K.json) or a
// training scenario with its case (trainer and rollout workers must load the same).
std::string FileFnv1a64(const std::vector<std::string>& paths);

}  // namespace wadc
