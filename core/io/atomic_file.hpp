// Results are written whole or not at all: a reader, a resumed run or a `wadc` killed at
// any instant sees the old file or the new one, never half of one. The text goes to a
// temporary file beside the target (the same file system, so that rename is atomic),
// which is flushed to disk (fsync) before it is renamed over the target, and the folder
// after, so that the rename itself survives a crash of the machine.
#pragma once

#include <fstream>
#include <string>

namespace wadc {

// Writes `text` as `path`. Throws InputError naming the path when it cannot.
void WriteFileAtomically(const std::string& path, const std::string& text);

// A result written in pieces (a CSV row by row): into a temporary file beside `path` until
// Commit() makes it `path`. Destroyed without Commit (an exception, a failed run that
// writes nothing), it removes the temporary file and `path` stays as it was.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, fsyncs and renames; throws InputError naming the path when any of it fails.
  void Commit();

 private:
  std::string path_;
  std::string temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace wadc
