// The kernel of RolloutBatch (rollout.hpp): one closed loop x_{t+1} = A_K x_t + xi_t over the
// window, its costs on the way. Plain arrays, no Eigen: the one source is compiled for the
// baseline (SSE2 on any x86-64), AVX2 and AVX-512, and the widest the CPU runs is chosen at
// run time (the default build targets plain x86-64).
//
// Only A_K x_t feeds the recursion; the products that do not, u_t = -K x_t and the risk's
// F'Q x_t, are batched over time: [-K; F'Q] times kChunkSteps states at once, one matrix
// product. Samples are not batched: A_K (64 x 64, 32 kB) stays in a 48 kB L1 through the
// window, and its aligned product ran as fast per term as a product over many columns, on 2/3
// of the terms of x_{t+1} = [A B] [x; u] for a block of samples, whose [A B] and K_i do not
// fit in L1 together (that batching ran 1.9x slower per sample on the Zen 5 measured).
//
// The same bits on every instruction set and whatever the other samples: every entry is a sum
// over the same terms in the same order whatever the vector width or the tiles (rows are
// independent lanes, columns independent accumulators), and the file is built without
// contracting a * b + c into fused multiply-adds (core/CMakeLists.txt), which the baseline
// could not match.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace wadc::rollout_kernel {

enum class Isa { kBaseline, kAvx2, kAvx512 };

// The widest instruction set this CPU (and its OS) runs, and every one it runs.
Isa BestIsa();
std::vector<Isa> SupportedIsas();
const char* IsaName(Isa isa);

// Rows are padded with zeros to multiples of this: one AVX-512 packet, for every instruction
// set, so that all of them sum the same terms.
inline constexpr int kPad = 8;
constexpr int Padded(int rows) { return (rows + kPad - 1) / kPad * kPad; }

// Steps whose u_t and F'Q x_t are one product.
inline constexpr int kChunkSteps = 16;

// Zero-filled doubles aligned to a cache line: a packet never straddles two (straddling,
// the recursion ran 1.6x slower).
class Buffer {
 public:
  explicit Buffer(std::size_t size);
  double* data() { return data_.get(); }
  const double* data() const { return data_.get(); }

 private:
  struct Free {
    void operator()(double* p) const;
  };
  std::unique_ptr<double[], Free> data_;
};

// What every loop shares.
struct Model {
  const double* q = nullptr;  // diag Q, n8
  const double* r = nullptr;  // diag R, m8
  int n = 0;                  // states (rows of the noise)
  int n8 = 0, m8 = 0;         // states and inputs, padded
  int steps = 0;              // T
  double bound = 0.0;         // |x_i| beyond this (or not finite): diverged
};

// One closed loop; column-major arrays, zero padded, from Buffers.
struct Loop {
  const double* a_k = nullptr;    // A - B K: n8 x n8
  const double* g = nullptr;      // [-K; F'Q]: m8 + r8 rows, n8 columns
  int r8 = 0;                     // rows of F'Q, padded (0: no risk term)
  const double* qm3 = nullptr;    // Q M3 (n8), or null for M3 = 0
  const double* x0 = nullptr;     // n8
  const double* noise = nullptr;  // xi_t: n rows, noise_cols columns (t < noise_cols)
  int noise_cols = 0;
};

// A loop's sums over the window: x'Qx and u'Ru over t < T, and from t = 1 on the risk form
// 4 |F'Qx|^2 + 4 (Qx)'M3; meaningless where it diverged.
struct Sums {
  double state = 0.0, input = 0.0, risk = 0.0;
  bool diverged = false;
};

Sums RollLoop(Isa isa, const Model& model, const Loop& loop);

}  // namespace wadc::rollout_kernel
