// What every fuzz target asserts, in one place: a malformed input may only end in an
// InputError that names the file (or, for the loaders that solve the power flow, a
// SolverError); any other exception, a non-finite number in a result or a broken invariant
// is a finding, reported by abort() so that libFuzzer and the mutation driver both save
// the input.
#pragma once

#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "core/analysis/power_flow.hpp"
#include "core/error.hpp"

namespace wadc::fuzz {

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

inline void RequireFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) Finding(what + " is not finite after a successful load");
}

inline void RequireFinite(const Eigen::VectorXd& v, const std::string& what) {
  if (!v.allFinite()) Finding(what + " has a non-finite entry after a successful load");
}

inline void RequireFinite(const PowerFlowResult& p) {
  for (const auto* v : {&p.vm, &p.va_rad, &p.p_gen, &p.q_gen, &p.p_vsc, &p.q_vsc}) {
    RequireFinite(*v, "the power flow");
  }
}

// A folder of this process's own under the system's temporary folder, made once and
// removed when the process ends normally (a finding's abort keeps it, with the input).
inline const std::filesystem::path& ScratchDir() {
  struct Owned {
    std::filesystem::path dir;
    ~Owned() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  };
  static const Owned scratch = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("wadc-fuzz-" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(d);
    return Owned{d};
  }();
  return scratch.dir;
}

// The loaders read files: the input goes to `path` first.
inline void WriteInput(const std::filesystem::path& path, const std::uint8_t* data,
                       std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) Finding("cannot write the input to " + path.string());
}

// Runs `load`; returns whether it succeeded. An InputError must name `file` (where the
// problem is); a SolverError passes where `solver_errors` (a power flow that does not
// converge is no defect of the loader); anything else is a finding.
template <class Load>
bool LoadsOrRejects(const std::string& file, bool solver_errors, Load&& load) {
  try {
    load();
    return true;
  } catch (const InputError& e) {
    if (std::string(e.what()).find(file) == std::string::npos) {
      Finding(std::string("an InputError that does not name the file ") + file + ": " + e.what());
    }
  } catch (const SolverError& e) {
    if (!solver_errors) Finding(std::string("a SolverError from a loader: ") + e.what());
  } catch (const std::exception& e) {
    Finding(std::string("an exception other than InputError escaped (") + typeid(e).name() +
            "): " + e.what());
  } catch (...) {
    Finding("an exception that is no std::exception escaped");
  }
  return false;
}

}  // namespace wadc::fuzz
