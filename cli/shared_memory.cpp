#include "cli/shared_memory.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace wadc::cli {
namespace {

namespace fs = std::filesystem;

// RTPS well-known ports: PB + DG * domain + (offsets < DG): the whole range is the domain's.
constexpr int kPortBase = 7400;
constexpr int kDomainGain = 250;

// fastrtps_port<N> (its mutex: sem.fastrtps_port<N>_mutex, its listener lock: ..._el).
int PortOf(const std::string& file) {
  const std::string prefix = file.rfind("sem.", 0) == 0 ? "sem.fastrtps_port" : "fastrtps_port";
  if (file.rfind(prefix, 0) != 0) return -1;
  std::size_t used = 0;
  try {
    const int port = std::stoi(file.substr(prefix.size()), &used);
    return port;
  } catch (const std::exception&) {
    return -1;
  }
}

// fast_datasharing_<GUID prefix>_...: bytes 4 and 5 of the prefix are the low 16 bits of the
// writer process's pid, little endian. Stale when no live process has those low bits.
bool DataSharingWriterGone(const std::string& file) {
  if (file.rfind("fast_datasharing_", 0) != 0 || file.size() < 34) return false;
  const int low = std::stoi(file.substr(29, 2), nullptr, 16);
  const int high = std::stoi(file.substr(32, 2), nullptr, 16);
  const int pid_bits = low | (high << 8);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if ((std::stoi(name) & 0xffff) == pid_bits) return false;
  }
  return true;
}

}  // namespace

int RemoveStaleSharedMemory(int domain) {
  if (std::system("fastdds shm clean > /dev/null 2>&1") != 0) {
    spdlog::warn("'fastdds shm clean' failed (is fastdds-tools installed?)");
  }
  const int first = kPortBase + kDomainGain * domain;
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
    const std::string file = entry.path().filename().string();
    const int port = PortOf(file);
    bool stale = false;
    if (port >= first && port < first + kDomainGain && file.find("_el") == std::string::npos) {
      stale = !fs::exists(fs::path("/dev/shm") / ("fastrtps_port" + std::to_string(port) + "_el"));
    } else {
      stale = DataSharingWriterGone(file);
    }
    if (stale && fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace wadc::cli
