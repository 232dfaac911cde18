#include "core/learning/checkpoint.hpp"

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/matrix_io.hpp"
#include "core/io/yaml_node.hpp"

namespace wadc {
namespace {

const char* const kCheckpointFile = "checkpoint.json";

}  // namespace

void WriteCheckpoint(const std::filesystem::path& dir, long next_iteration,
                     const Eigen::MatrixXd& k) {
  const std::string gain = "checkpoint-" + std::to_string(next_iteration) + ".csv";
  WriteMatrixCsv((dir / gain).string(), k);
  std::string previous;
  if (std::filesystem::exists(dir / kCheckpointFile)) {
    previous = YamlNode::LoadFile((dir / kCheckpointFile).string()).String("gain", "");
  }
  WriteFileAtomically(
      (dir / kCheckpointFile).string(),
      "{\"next_iteration\": " + std::to_string(next_iteration) + ", \"gain\": \"" + gain + "\"}\n");
  if (!previous.empty() && previous != gain) std::filesystem::remove(dir / previous);
}

Checkpoint ReadCheckpoint(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kCheckpointFile;
  if (!std::filesystem::exists(file)) {
    throw InputError(dir.string() + ": no checkpoint.json to resume from");
  }
  const YamlNode json = YamlNode::LoadFile(file.string());  // JSON is YAML
  Checkpoint c;
  c.next_iteration = json.Integer("next_iteration");
  c.gain_file = (dir / json.String("gain")).string();
  c.k = ReadMatrixCsv(c.gain_file);
  return c;
}

}  // namespace wadc
