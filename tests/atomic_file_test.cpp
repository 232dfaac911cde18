// Results are replaced whole: the old file until the new one is complete, then the new one,
// and no temporary file left behind by a writer that finished or gave up.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "wadc_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int FilesIn(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, ReplacesTheFileWholeAndLeavesNothingElse) {
  const fs::path dir = FreshDir("atomic_replace");
  const std::string file = (dir / "summary.json").string();
  wadc::WriteFileAtomically(file, "old\n");
  wadc::WriteFileAtomically(file, "new\n");
  EXPECT_EQ(Read(file), "new\n");
  EXPECT_EQ(FilesIn(dir), 1);
}

TEST(AtomicFile, UntilCommittedTheOldFileStays) {
  const fs::path dir = FreshDir("atomic_stream");
  const std::string file = (dir / "trajectory.csv").string();
  wadc::WriteFileAtomically(file, "t\n0\n");
  {
    wadc::AtomicFile table(file);
    table.stream() << "t\n0\n1\n";
    EXPECT_EQ(Read(file), "t\n0\n") << "the new rows are visible before Commit";
    table.Commit();
  }
  EXPECT_EQ(Read(file), "t\n0\n1\n");
  {
    wadc::AtomicFile abandoned(file);  // e.g. an exception before Commit
    abandoned.stream() << "half";
  }
  EXPECT_EQ(Read(file), "t\n0\n1\n");
  EXPECT_EQ(FilesIn(dir), 1) << "a temporary file was left behind";
}

TEST(AtomicFile, AFolderThatDoesNotExistIsAnErrorNamingTheFile) {
  const std::string file = (FreshDir("atomic_missing") / "no" / "K.csv").string();
  try {
    wadc::WriteFileAtomically(file, "1\n");
    FAIL() << "no error";
  } catch (const wadc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

}  // namespace
