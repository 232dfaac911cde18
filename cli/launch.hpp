// `wadc launch`: one distributed run of a scenario, and the training launch that runs
// several (cli/launch_training.cpp).
#pragma once

#include <string>
#include <vector>

#include "core/simulation/scenario.hpp"

namespace wadc::cli {

struct LaunchRequest {
  std::string scenario;
  std::string out;
  int domain = -1;  // -1: the scenario's launch.domain
  bool plot = true;
  std::string secure;  // DDS Security folder (wadc security init), passed on; empty: none
  std::string host;    // launch.hosts' host whose processes to start; empty: all, here
};

// Runs the scenario's processes into r.out; returns the exit code (0, or grid_sim's, or
// 130 after Ctrl-C). A scenario with a `train` section trains first (RunTrainingLaunch).
int RunLaunch(const LaunchRequest& r);

// The `train` section: rollouts of the linear plant over DDS for the statistics of xi',
// SGDmax with trainer workers over DDS, then the run with the trained gain into r.out.
int RunTrainingLaunch(const LaunchRequest& r, const Scenario& s);

// What `wadc launch --host` without --secure says of a host on an address other than
// loopback (127.0.0.0/8): anyone on its network can join the domain, read every topic and
// write any sample (docs/security.md, "Threat model"). Empty when secure or on loopback.
std::string PlainAcrossHostsWarning(const LaunchHost& host, bool secure);

// A program beside wadc (CMake puts every program in build/bin).
std::string ProgramPath(const std::string& program);

// With a security folder: checks the files of these identities (InputError naming the file)
// and gives the `--secure DIR` every process it starts takes; none without.
std::vector<std::string> SecureArguments(const std::string& secure_dir,
                                         const std::vector<std::string>& identities);

}  // namespace wadc::cli
