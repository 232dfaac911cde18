// The delay margin of a feedback gain: the largest fixed, equal WAMS link delay (whole
// steps) it keeps stable. With every link h steps late, control node l computes
// u_l = -K_l x~(l), x~(l) its own SG's state undelayed and every other state h steps old,
// so the closed loop is the delay difference equation
//
//     x_{t+1} = A1 x_t + A2 x_{t-h},   A1 = A - B K_own,   A2 = -B K_remote.
//
// Its characteristic polynomial p(z) = det(z^{h+1} I - z^h A1 - A2) has n (h + 1) roots and
// p(z) = z^{n h} g(z), g(z) = det(z I - A1 - z^{-h} A2). By the argument principle the
// roots on or outside the unit circle number n - W, W the winding number of g around 0
// along |z| = 1: no lifted n (h + 1) state matrix is formed.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace wadc {

// x_{t+1} = a1 x_t + a2 x_{t-h}.
struct DelaySystem {
  Eigen::MatrixXd a1;
  Eigen::MatrixXd a2;
};

// The loop u = -K x~ of the discrete model (a, b), K's rows the first columns of b, where
// remote_mask (K's shape) is 1 on the entries that reach a node through a link and 0 on
// those of its own SG: A1 = A - B (K - K o mask), A2 = -B (K o mask).
DelaySystem DelayedFeedback(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                            const Eigen::MatrixXd& k, const Eigen::MatrixXd& remote_mask);

// Winding number of g(z) = det(z I - A1 - z^{-h} A2) around 0 along |z| = 1, h >= 1. The
// upper half circle is sampled (4096 + 32 h angles) and refined where the phase of g jumps
// by more than pi / 4 between neighbours until no such jump is left; the lower half mirrors
// it (g(conj z) = conj g(z)). Throws SolverError for a root on the circle (refinement
// below 1e-10 rad) or a count that is not an integer.
int WindingNumber(const DelaySystem& s, int h);

// The characteristic roots on or outside the unit circle at delay h. At h = 0 the
// eigenvalues of A1 + A2 themselves, those within rounding of the circle counted (the open
// loop's common rotor angle has its root at z = 1 exactly, where the phase of g is
// undefined).
int UnstableRootCount(const DelaySystem& s, int h);

// The outcome of a margin search over h in [0, max_steps].
struct DelayMargin {
  enum class Status { kOk, kBeyond, kUnstable };
  Status status = Status::kOk;
  std::optional<int> h_max_steps;  // none when unstable without delay
};

// The largest h in [0, max_steps] with stable(h), by bisection, assuming one crossing from
// stable to unstable: kOk (stable at h, unstable at h + 1), kBeyond (stable at max_steps)
// or kUnstable (unstable at 0).
DelayMargin BisectMargin(const std::function<bool(int)>& stable, int max_steps);

// "ok", "beyond", "unstable".
std::string StatusName(DelayMargin::Status status);

// The margin as the design table prints it: "0.23 s", "> 1.00 s" or "unstable at 0".
std::string DescribeMargin(const DelayMargin& m, int max_steps, double step_s);

// The probes of a margin search, each delay run once and kept: the searches of several
// criteria on the same runs share them.
template <class Probe>
class ProbeRecords {
 public:
  ProbeRecords(std::function<Probe(int)> run, std::function<void(const Probe&)> progress)
      : run_(std::move(run)), progress_(std::move(progress)) {}
  const Probe& At(int h) {
    auto it = records_.find(h);
    if (it == records_.end()) {
      it = records_.emplace(h, run_(h)).first;
      if (progress_) progress_(it->second);
    }
    return it->second;
  }
  std::vector<Probe> ByDelay() const {
    std::vector<Probe> out;
    for (const auto& [h, probe] : records_) out.push_back(probe);
    return out;
  }

 private:
  std::function<Probe(int)> run_;
  std::function<void(const Probe&)> progress_;
  std::map<int, Probe> records_;
};

// One probe of the linear search.
struct LinearProbe {
  int h = 0;
  int unstable_roots = 0;
  bool stable() const { return unstable_roots == 0; }
};

struct LinearDelayMargin {
  DelayMargin margin;
  std::vector<LinearProbe> probes;  // by h
};

// The delay system's margin over [0, max_steps]; each new probe goes to `progress`.
LinearDelayMargin LinearMargin(const DelaySystem& s, int max_steps,
                               const std::function<void(const LinearProbe&)>& progress = {});

}  // namespace wadc
