#include "core/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"

namespace wadc {
namespace {

// A name of this process and this write alone: two processes (or threads) writing the same
// result must not share a temporary file. A killed writer leaves its temporary behind,
// never the target half written.
std::string TemporaryBeside(const std::string& path) {
  static std::atomic<unsigned long> count{0};
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
         std::to_string(count++);
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  const int error = errno;
  throw InputError(path + ": cannot write the result: " + what + ": " + std::strerror(error));
}

void Sync(const std::string& path, const std::string& file, int flags) {
  const int fd = ::open(file.c_str(), flags | O_CLOEXEC);
  if (fd < 0) Fail(path, "open " + file);
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) Fail(path, "fsync " + file);
}

// fsync the data, rename over the target, fsync the folder that now names it.
void Publish(const std::string& temporary, const std::string& path) {
  Sync(path, temporary, O_WRONLY);
  if (::rename(temporary.c_str(), path.c_str()) != 0) Fail(path, "rename " + temporary);
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  Sync(path, folder.empty() ? "." : folder.string(), O_RDONLY | O_DIRECTORY);
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.Commit();
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temporary_(TemporaryBeside(path_)) {
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) Fail(path_, "create " + temporary_);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::Commit() {
  out_.flush();
  if (!out_) Fail(path_, "write " + temporary_);
  out_.close();
  if (out_.fail()) Fail(path_, "close " + temporary_);
  Publish(temporary_, path_);
  committed_ = true;
}

}  // namespace wadc
