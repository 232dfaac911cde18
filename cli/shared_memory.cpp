#include "cli/shared_memory.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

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

// Whether a live process holds `lock_file` (Fast DDS's "_el" file of a port or segment: its
// owner holds an flock on it while it lives).
bool HeldByALiveProcess(const fs::path& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return true;  // gone meanwhile, or not ours to judge
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

// What `fastdds shm clean` removes, of every domain, without its Python start-up (a third of
// a second at the end of each launch): each port or segment whose "_el" lock no live
// process holds, with the lock and, for a port, its mutex.
int RemoveZombies() {
  int removed = 0;
  std::error_code ec;
  std::vector<fs::path> locks;
  for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
    const std::string file = entry.path().filename().string();
    const bool lock = file.size() > 3 && file.compare(file.size() - 3, 3, "_el") == 0;
    if (lock && file.rfind("fastrtps_", 0) == 0) locks.push_back(entry.path());
  }
  for (const fs::path& lock : locks) {
    if (HeldByALiveProcess(lock)) continue;
    const std::string owner =
        lock.filename().string().substr(0, lock.filename().string().size() - 3);
    for (const std::string& f : {owner, lock.filename().string(), "sem." + owner + "_mutex"}) {
      if (fs::remove(fs::path("/dev/shm") / f, ec)) ++removed;
    }
  }
  return removed;
}

}  // namespace

int RemoveStaleSharedMemory(int domain) {
  int removed = RemoveZombies();
  const int first = kPortBase + kDomainGain * domain;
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
