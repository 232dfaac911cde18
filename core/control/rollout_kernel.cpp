#include "core/control/rollout_kernel.hpp"

#include <algorithm>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <utility>

namespace wadc::rollout_kernel {
namespace {

constexpr std::align_val_t kAlignment{64};  // a cache line, an AVX-512 packet

// GCC's vectors of doubles: each function gets the instructions of its target for them.
typedef double V2 __attribute__((vector_size(16)));
typedef double V4 __attribute__((vector_size(32)));
typedef double V8 __attribute__((vector_size(64)));

template <typename V>
constexpr int kLanes = sizeof(V) / sizeof(double);

// The vector registers of each set.
struct Baseline {
  using V = V2;
  static constexpr int kRegisters = 16;
};
struct Avx2 {
  using V = V4;
  static constexpr int kRegisters = 16;
};
struct Avx512 {
  using V = V8;
  static constexpr int kRegisters = 32;
};

// The columns of a tile of the chunk's product [-K; F'Q] X.
constexpr int kChunkColumns = 4;
// The most packets of rows of a tile: 64 states in AVX-512 packets.
constexpr int kMaxTileRows = 8;

// The packets of rows of a tile of C columns: a power of 2 (dividing the 8 packets of 64
// states), as many as the registers hold with their accumulators, the packets of a reused
// over the columns and a broadcast. A single column, A_K x, gets the most rows: its sums are
// one chain each, which would otherwise wait on the adder.
template <typename T, int C>
constexpr int TileRows() {
  const auto fits = [](int p) { return p * C + (C > 1 ? p : 0) + 2 <= T::kRegisters; };
  int p = 1;
  while (2 * p <= kMaxTileRows && fits(2 * p)) p *= 2;
  return p;
}

#define WADC_INLINE inline __attribute__((always_inline))

// Packets at multiples of their size from a Buffer's start: aligned, which also keeps the
// generic tuning from splitting 256-bit moves in two (and the tiles out of registers).
template <typename V>
WADC_INLINE void Load(V& v, const double* p) {
  __builtin_memcpy(&v, __builtin_assume_aligned(p, sizeof(V)), sizeof v);
}
template <typename V>
WADC_INLINE void Store(double* p, const V& v) {
  __builtin_memcpy(__builtin_assume_aligned(p, sizeof(V)), &v, sizeof v);
}

// y = a z for P packets of rows and C columns (a: ld rows and `depth` columns; z: ldz rows;
// y: ldy rows): one sum each, over the inner dimension in order.
template <typename V, int P, int C>
WADC_INLINE void Tile(const double* a, int ld, int depth, const double* z, int ldz, double* y,
                      int ldy) {
  constexpr int L = kLanes<V>;
  V acc[P][C];
  for (int p = 0; p < P; ++p) {
    for (int c = 0; c < C; ++c) acc[p][c] = V{};
  }
  for (int j = 0; j < depth; ++j) {
    for (int c = 0; c < C; ++c) {
      const double s = z[c * ldz + j];
      for (int p = 0; p < P; ++p) {
        V column;  // loaded once for the C columns: the compiler reuses it
        Load(column, a + j * ld + p * L);
        acc[p][c] += column * s;
      }
    }
  }
  for (int p = 0; p < P; ++p) {
    for (int c = 0; c < C; ++c) Store(y + c * ldy + p * L, acc[p][c]);
  }
}

// Tile<V, rest, C> for rest = 1 ... R.
template <typename V, int C, int... R>
WADC_INLINE void RestTile(std::integer_sequence<int, R...>, int rest, const double* a, int ld,
                          int depth, const double* z, int ldz, double* y, int ldy) {
  ((rest == R + 1 ? Tile<V, R + 1, C>(a, ld, depth, z, ldz, y, ldy) : void()), ...);
}

// y = a z for C columns, all `rows` rows of a (a multiple of the packet).
template <typename T, int C>
WADC_INLINE void Columns(const double* a, int rows, int depth, const double* z, int ldz, double* y,
                         int ldy) {
  using V = typename T::V;
  constexpr int L = kLanes<V>, P = TileRows<T, C>();
  int row = 0;
  for (; row + P * L <= rows; row += P * L)
    Tile<V, P, C>(a + row, rows, depth, z, ldz, y + row, ldy);
  RestTile<V, C>(std::make_integer_sequence<int, P - 1>{}, (rows - row) / L, a + row, rows, depth,
                 z, ldz, y + row, ldy);
}

// y = a z for `cols` columns: kChunkColumns at a time, then one by one.
template <typename T>
WADC_INLINE void Product(const double* a, int rows, int depth, const double* z, int ldz, int cols,
                         double* y, int ldy) {
  int c = 0;
  for (; c + kChunkColumns <= cols; c += kChunkColumns) {
    Columns<T, kChunkColumns>(a, rows, depth, z + c * ldz, ldz, y + c * ldy, ldy);
  }
  for (; c < cols; ++c) Columns<T, 1>(a, rows, depth, z + c * ldz, ldz, y + c * ldy, ldy);
}

// |x_i| <= bound for every i (false for a NaN): the largest |x_i| lane by lane, and v - v,
// which is 0 but for an infinite or NaN v (selects and arithmetic only: comparison masks
// as integer vectors would leave the vector unit on AVX-512F).
template <typename V>
WADC_INLINE bool Bounded(const double* x, int rows, double bound) {
  constexpr int L = kLanes<V>;
  V largest{}, poison{};
  for (int i = 0; i < rows; i += L) {
    V v;
    Load(v, x + i);
    const V minus = -v;
    largest = largest > v ? largest : v;
    largest = largest > minus ? largest : minus;
    poison += v - v;
  }
  for (int l = 0; l < L; ++l) {
    if (!(largest[l] <= bound) || poison[l] != 0.0) return false;
  }
  return true;
}

// acc_i += (w_i v_i) v_i, row by row (w null: 1).
template <typename V>
WADC_INLINE void AddSquares(double* acc, const double* w, const double* v, int rows) {
  constexpr int L = kLanes<V>;
  for (int i = 0; i < rows; i += L) {
    V a, x, s;
    Load(a, acc + i);
    Load(x, v + i);
    if (w != nullptr) {
      V wi;
      Load(wi, w + i);
      s = wi * x;
    } else {
      s = x;
    }
    Store(acc + i, a + s * x);
  }
}

template <typename V>
WADC_INLINE void Add(double* acc, const double* v, int rows) {
  constexpr int L = kLanes<V>;
  for (int i = 0; i < rows; i += L) {
    V a, x;
    Load(a, acc + i);
    Load(x, v + i);
    Store(acc + i, a + x);
  }
}

double Sum(const double* v, int rows) {
  double s = 0.0;
  for (int i = 0; i < rows; ++i) s += v[i];
  return s;
}

// A loop's states of the current chunk (kChunkSteps + 1 columns: the last is the next
// chunk's first), their [u; z] and the sums, kept row by row (lanes) and added up in row
// order at the end.
struct LoopState {
  LoopState(const Model& m, const Loop& loop)
      : g8(m.m8 + loop.r8),
        states(static_cast<std::size_t>(m.n8) * (kChunkSteps + 1)),
        products(static_cast<std::size_t>(g8) * kChunkSteps),
        state(m.n8),
        input(m.m8),
        risk(std::max(loop.r8, 1)),
        linear(m.n8) {
    std::copy(loop.x0, loop.x0 + m.n8, states.data());
  }
  int g8;
  Buffer states, products, state, input, risk, linear;
};

// u_t and F'Q x_t of the chunk's first `filled` states (x_first ...) and their costs.
template <typename T>
WADC_INLINE void Flush(const Model& m, const Loop& loop, int first, int filled, LoopState& s) {
  using V = typename T::V;
  Product<T>(loop.g, s.g8, m.n8, s.states.data(), m.n8, filled, s.products.data(), s.g8);
  for (int c = 0; c < filled; ++c) {
    const double* w = s.products.data() + c * s.g8;
    AddSquares<V>(s.input.data(), m.r, w, m.m8);
    if (first + c > 0) AddSquares<V>(s.risk.data(), nullptr, w + m.m8, loop.r8);  // x_0 is given
  }
}

template <typename T>
WADC_INLINE Sums Roll(const Model& m, const Loop& loop) {
  using V = typename T::V;
  LoopState s(m, loop);
  int first = 0, filled = 0;  // the chunk's first step, and its states so far
  for (int t = 0; t < m.steps; ++t) {
    double* x = s.states.data() + filled * m.n8;
    if (!Bounded<V>(x, m.n8, m.bound)) return {0.0, 0.0, 0.0, true};
    AddSquares<V>(s.state.data(), m.q, x, m.n8);
    if (t > 0 && loop.qm3 != nullptr) Add<V>(s.linear.data(), x, m.n8);
    double* next = x + m.n8;
    Columns<T, 1>(loop.a_k, m.n8, m.n8, x, m.n8, next, m.n8);
    if (t < loop.noise_cols) {
      const double* xi = loop.noise + static_cast<std::size_t>(t) * m.n;
      for (int i = 0; i < m.n; ++i) next[i] += xi[i];
    }
    if (++filled < kChunkSteps) continue;
    Flush<T>(m, loop, first, filled, s);
    std::copy(next, next + m.n8, s.states.data());
    first += filled;
    filled = 0;
  }
  if (filled > 0) Flush<T>(m, loop, first, filled, s);
  Sums out;
  out.state = Sum(s.state.data(), m.n8);
  out.input = Sum(s.input.data(), m.m8);
  out.risk = 4.0 * Sum(s.risk.data(), loop.r8);
  if (loop.qm3 != nullptr) {
    double linear = 0.0;
    for (int i = 0; i < m.n8; ++i) linear += loop.qm3[i] * s.linear.data()[i];
    out.risk += 4.0 * linear;
  }
  return out;
}

Sums RollBaseline(const Model& m, const Loop& loop) { return Roll<Baseline>(m, loop); }

#if defined(__x86_64__)
__attribute__((target("avx2"))) Sums RollAvx2(const Model& m, const Loop& loop) {
  return Roll<Avx2>(m, loop);
}
__attribute__((target("avx512f"))) Sums RollAvx512(const Model& m, const Loop& loop) {
  return Roll<Avx512>(m, loop);
}
#endif

}  // namespace

Buffer::Buffer(std::size_t size)
    : data_(static_cast<double*>(::operator new[](size * sizeof(double), kAlignment))) {
  std::fill(data_.get(), data_.get() + size, 0.0);
}

void Buffer::Free::operator()(double* p) const { ::operator delete[](p, kAlignment); }

Isa BestIsa() {
  static const Isa best = SupportedIsas().back();
  return best;
}

std::vector<Isa> SupportedIsas() {
  std::vector<Isa> out{Isa::kBaseline};
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) out.push_back(Isa::kAvx2);
  if (__builtin_cpu_supports("avx512f")) out.push_back(Isa::kAvx512);
#endif
  return out;
}

const char* IsaName(Isa isa) {
  switch (isa) {
    case Isa::kAvx512:
      return "avx512";
    case Isa::kAvx2:
      return "avx2";
    default:
      return "baseline";
  }
}

Sums RollLoop(Isa isa, const Model& model, const Loop& loop) {
  for (const double* p : {model.q, model.r, loop.a_k, loop.g, loop.qm3}) {
    if (reinterpret_cast<std::uintptr_t>(p) % static_cast<std::size_t>(kAlignment) != 0) {
      throw std::invalid_argument("rollout kernel: an array not from a Buffer (misaligned)");
    }
  }
#if defined(__x86_64__)
  if (isa == Isa::kAvx512) return RollAvx512(model, loop);
  if (isa == Isa::kAvx2) return RollAvx2(model, loop);
#endif
  return RollBaseline(model, loop);
}

#undef WADC_INLINE

}  // namespace wadc::rollout_kernel
