// Where the tests find the project's files, and a scratch file helper.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace wadc::test {

inline std::string SourcePath(const std::string& relative) {
  return std::string(WADC_SOURCE_DIR) + "/" + relative;
}
inline std::string Ieee68() { return SourcePath("scenarios/cases/ieee68.yaml"); }
inline std::string Wscc9() { return SourcePath("tests/data/wscc9.yaml"); }

// Writes `text` to a fresh file under the test temp dir and returns its path.
inline std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// WriteTemp under a name private to the running gtest (ctest runs tests in parallel).
inline std::string TempForThisTest(const std::string& name, const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return WriteTemp(std::string(info->test_suite_name()) + "." + info->name() + "." + name, text);
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace wadc::test
