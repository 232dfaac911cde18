// The checkpoint of an SGDmax run: a gain file of its own plus checkpoint.json naming it and
// the iteration to continue from.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <string>

namespace wadc {

struct Checkpoint {
  long next_iteration = 0;
  std::string gain_file;  // the checkpoint's gain, a path in the run folder
  Eigen::MatrixXd k;
};

// Writes the checkpoint of gain k before iteration `next_iteration` into `dir`, each file
// atomically, the gain first: a run killed at any instant leaves a consistent pair. The
// previous checkpoint's gain file goes once the new one is named.
void WriteCheckpoint(const std::filesystem::path& dir, long next_iteration,
                     const Eigen::MatrixXd& k);

// The checkpoint in `dir`; InputError when there is none to resume from.
Checkpoint ReadCheckpoint(const std::filesystem::path& dir);

}  // namespace wadc
