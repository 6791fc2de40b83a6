#include "pose_codec.hpp"

#include "steadyhand/base/power_of_two.hpp"
#include "steadyhand/base/simd_intrinsics.hpp"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace sh::pose_codec {

namespace {

std::uint64_t get_u64(const char* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

std::uint64_t zigzag(std::uint64_t v) noexcept {
  const auto s = static_cast<std::int64_t>(v);
  return (v << 1) ^ static_cast<std::uint64_t>(s >> 63);
}
std::uint64_t unzigzag(std::uint64_t v) noexcept { return (v >> 1) ^ (0 - (v & 1U)); }
std::uint32_t zigzag32(std::uint32_t v) noexcept {
  const auto s = static_cast<std::int32_t>(v);
  return (v << 1) ^ static_cast<std::uint32_t>(s >> 31);
}
std::uint32_t unzigzag32(std::uint32_t v) noexcept { return (v >> 1) ^ (0U - (v & 1U)); }

// Column order in the payload: qw last, after the qx, qy, qz its unit-norm prediction uses.
constexpr int kColumnOrder[7] = {0, 1, 2, 4, 5, 6, 3};
constexpr std::size_t kQw = 3;

// Writes `r` as `width` byte planes: the least significant byte of every value, then the next …
void put_planes(std::string& raw, const std::vector<std::uint64_t>& r, int width) {
  const std::size_t at = raw.size(), n = r.size();
  raw.resize(at + static_cast<std::size_t>(width) * n);
  char* out = raw.data() + at;
  for (int byte = 0; byte < width; ++byte, out += n)
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<char>((r[i] >> (8 * byte)) & 0xffU);
}

// Reads n values of `width` byte planes into `r`.
bool get_planes(Cursor& c, std::size_t n, int width, std::vector<std::uint64_t>& r) {
  if (static_cast<std::size_t>(c.end - c.p) < static_cast<std::size_t>(width) * n) return c.ok = false, false;
  r.assign(n, 0);
  for (int byte = 0; byte < width; ++byte)
    for (std::size_t i = 0; i < n; ++i)
      r[i] |= static_cast<std::uint64_t>(static_cast<unsigned char>(*c.p++)) << (8 * byte);
  return true;
}

// The unit-norm prediction of qw from the tick's qx, qy, qz (evaluated left to right in
// doubles, 0 when the argument is <= 0), with the sign of the previous qw.
double unit_norm_w(const PoseBits& b, double prev_w) noexcept {
  const double x = std::bit_cast<double>(b[4]), y = std::bit_cast<double>(b[5]), z = std::bit_cast<double>(b[6]);
  const double s = 1.0 - x * x - y * y - z * z;
  const double w = s > 0 ? std::sqrt(s) : 0.0;
  return std::signbit(prev_w) ? -w : w;
}

// ---- Version 1 and 2: integer extrapolation of the bit patterns. ----

std::uint64_t predict_bits(int order, std::uint64_t u1, std::uint64_t u2, std::uint64_t u3) noexcept {
  switch (order) {
    case 1:
      return u1;
    case 2:
      return 2 * u1 - u2;
    default:
      return 3 * u1 - 3 * u2 + u3;
  }
}

int width_bytes(std::uint64_t v) noexcept { return (std::bit_width(v) + 7) / 8; }

// ---- Version 3: value-domain extrapolation, residuals between order-preserving keys. ----

constexpr int kMaxOrder = 9;   // polynomial orders 1 … 9
constexpr int kUnitNorm = 10;  // qw only: sqrt(1 − qx² − qy² − qz²)
constexpr std::uint8_t kFloat32 = 0x10;

// The order-preserving bijections of bit patterns onto unsigned integers (negative values flipped):
// a prediction a few ulps off gives a small difference of keys, across zero included.
std::uint64_t key64(std::uint64_t u) noexcept { return (u >> 63) ? ~u : u ^ (std::uint64_t{1} << 63); }
std::uint64_t unkey64(std::uint64_t k) noexcept { return (k >> 63) ? k ^ (std::uint64_t{1} << 63) : ~k; }
std::uint32_t key32(std::uint32_t u) noexcept { return (u >> 31) ? ~u : u ^ (std::uint32_t{1} << 31); }
std::uint32_t unkey32(std::uint32_t k) noexcept { return (k >> 31) ? k ^ (std::uint32_t{1} << 31) : ~k; }

// Whether the double (bit pattern u) holds exactly a float32: ±0, a float normal (exponent in
// [−126, 127], the 29 low mantissa bits zero) or a float subnormal (a multiple of 2⁻¹⁴⁹ below
// 2⁻¹²⁶). Decided on the bits, not by a cast there and back, which GCC 12's vectoriser may fold away.
bool float_exact(std::uint64_t u) noexcept {
  const auto e = static_cast<int>((u >> 52) & 0x7ffU);
  const std::uint64_t m = u & ((std::uint64_t{1} << 52) - 1);
  if (e == 0) return m == 0;                                                   // ±0 (double subnormals are too small)
  if (e >= 1023 - 126 && e <= 1023 + 127) return (m & ((1U << 29) - 1)) == 0;  // a float normal
  if (e < 1023 - 149 || e > 1023 + 127) return false;  // below 2⁻¹⁴⁹, above FLT_MAX, inf, NaN
  // A float subnormal: the significand (with its implicit 1) a multiple of 2^(926 − e).
  const std::uint64_t significand = m | (std::uint64_t{1} << 52);
  return (significand & ((std::uint64_t{1} << (926 - e)) - 1)) == 0;
}

// The backward differences of the values seen so far in the chunk, d[j] = ∇ʲ of the latest
// value; the extrapolation of order k is d[0] + d[1] + … + d[k−1] (summed in that order), of
// order min(k, seen) at the chunk's first ticks (0 before the first). Only the first `levels`
// differences are kept (a level never feeds a lower one: those are the same bits either way), so
// that the reader of an order-k column updates k of them. T is double for version 3's values and
// std::uint64_t for version 4's grid multiples (wrapping arithmetic, so exact).
template <class T>
class Extrapolator {
 public:
  explicit Extrapolator(int levels = kMaxOrder) noexcept : levels_(levels) {}
  T predict(int order) const noexcept {
    const int k = std::min(order, seen_);
    T p = 0;
    for (int j = 0; j < k; ++j) p += d_[static_cast<std::size_t>(j)];
    return p;
  }
  /// Calls f(k, prediction of order k) for k = 1 … kMaxOrder, each the same value predict(k) gives.
  template <class F>
  void each_prediction(F&& f) const noexcept {
    T p = 0;
    for (int k = 1; k <= kMaxOrder; ++k) {
      if (k <= seen_) p += d_[static_cast<std::size_t>(k - 1)];
      f(k, p);
    }
  }
  void push(T v) noexcept {
    T cur = v;
    for (std::size_t j = 0; j < static_cast<std::size_t>(levels_); ++j) {
      const T next = cur - d_[j];
      d_[j] = cur;
      cur = next;
    }
    seen_ = std::min(seen_ + 1, kMaxOrder);
  }

 private:
  std::array<T, kMaxOrder> d_{};
  int levels_;
  int seen_ = 0;
};

// The key of prediction p in the column's width; a non-finite (or, in float32, out of range)
// prediction counts as 0, so that every value of the column is reachable and no cast overflows.
std::uint64_t prediction_key(double p, bool f32) noexcept {
  if (f32) {
    if (!(std::abs(p) <= static_cast<double>(std::numeric_limits<float>::max()))) p = 0.0;
    return key32(std::bit_cast<std::uint32_t>(static_cast<float>(p)));
  }
  if (!std::isfinite(p)) p = 0.0;
  return key64(std::bit_cast<std::uint64_t>(p));
}

std::uint64_t value_key(std::uint64_t u, bool f32) noexcept {
  if (f32) return key32(std::bit_cast<std::uint32_t>(static_cast<float>(std::bit_cast<double>(u))));
  return key64(u);
}

std::uint64_t residual(std::uint64_t key, std::uint64_t pred, bool f32) noexcept {
  if (f32) return zigzag32(static_cast<std::uint32_t>(key) - static_cast<std::uint32_t>(pred));
  return zigzag(key - pred);
}

// The bit pattern (as a double's) of the value whose residual from `pred` is r.
std::uint64_t value_bits(std::uint64_t r, std::uint64_t pred, bool f32) noexcept {
  if (f32) {
    const std::uint32_t k = static_cast<std::uint32_t>(pred) + unzigzag32(static_cast<std::uint32_t>(r));
    return std::bit_cast<std::uint64_t>(static_cast<double>(std::bit_cast<float>(unkey32(k))));
  }
  return unkey64(pred + unzigzag(r));
}

// One column's predictor state: the extrapolation (the levels `predictor` needs, all of them for
// kMaxOrder) and, for qw, the previous value.
struct ColumnPredictor {
  explicit ColumnPredictor(int predictor) noexcept : ex(predictor == kUnitNorm ? 0 : predictor) {}
  Extrapolator<double> ex;
  double prev = 0.0;
  double predict(int predictor, const PoseBits& tick) const noexcept {
    return predictor == kUnitNorm ? unit_norm_w(tick, prev) : ex.predict(predictor);
  }
  void push(double v) noexcept {
    ex.push(v);
    prev = v;
  }
};

// The residuals of column `col` with `predictor` into r.
void column_residuals(const std::vector<PoseBits>& bits, std::size_t col, int predictor, bool f32,
                      std::vector<std::uint64_t>& r) {
  ColumnPredictor pr(predictor);
  r.resize(bits.size());
  for (std::size_t i = 0; i < bits.size(); ++i) {
    const std::uint64_t u = bits[i][col];
    r[i] = residual(value_key(u, f32), prediction_key(pr.predict(predictor, bits[i]), f32), f32);
    pr.push(std::bit_cast<double>(u));
  }
}

// A coding's choice for a column: its predictor or order, and the bits of its residuals in total.
using Choice = std::pair<int, std::uint64_t>;
// The choice of a coding the column cannot take: it loses to every other.
constexpr Choice kNoChoice{0, ~std::uint64_t{0}};

// The first least of costs[1 … last] (min_element's choice) and its index.
template <std::size_t N>
Choice first_least(const std::array<std::uint64_t, N>& costs, int last) noexcept {
  const auto best = std::min_element(costs.begin() + 1, costs.begin() + last + 1);
  return {static_cast<int>(best - costs.begin()), *best};
}

// The predictor (1 … kMaxOrder, or kUnitNorm for qw) whose residuals in column `col` have the
// fewest bits in total, and that total: one pass that tries them all. A total only grows, so once
// every predictor's total so far exceeds `beaten_by` (the bits of another coding of the column),
// none can end below it: the pass stops there and says so with predictor 0.
Choice best_predictor(const std::vector<PoseBits>& bits, std::size_t col, bool f32, std::uint64_t beaten_by) {
  std::array<std::uint64_t, kUnitNorm + 1> cost{};
  ColumnPredictor pr(kMaxOrder);
  const int last = col == kQw ? kUnitNorm : kMaxOrder;
  // How often the totals are compared with beaten_by: rarely enough to cost nothing.
  constexpr std::size_t kCheckEvery = 64;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    const PoseBits& tick = bits[i];
    const std::uint64_t key = value_key(tick[col], f32);
    const auto add = [&](int k, double p) {
      cost[static_cast<std::size_t>(k)] +=
          static_cast<std::uint64_t>(std::bit_width(residual(key, prediction_key(p, f32), f32)));
    };
    pr.ex.each_prediction(add);
    if (col == kQw) add(kUnitNorm, pr.predict(kUnitNorm, tick));
    pr.push(std::bit_cast<double>(tick[col]));
    if ((i + 1) % kCheckEvery == 0)
      if (const std::uint64_t so_far = first_least(cost, last).second; so_far > beaten_by) return {0, so_far};
  }
  return first_least(cost, last);
}

// ---- Version 4: columns of multiples of a power of two, as integers. ----

constexpr std::uint8_t kGrid = 0x20;
constexpr int kMaxGridExponent = 40;  // steps 1 … 2⁻⁴⁰
constexpr std::int64_t kMaxGridMultiple = std::int64_t{1} << 53;

// The smallest e ≥ 0 with v·2ᵉ an integer, for a finite v that is not −0; -1 for −0, a NaN or an
// infinity (which no multiple k·2⁻ᵉ decodes to bit for bit).
int grid_exponent(std::uint64_t u) noexcept {
  if (u == 0) return 0;
  const auto e = static_cast<int>((u >> 52) & 0x7ffU);
  if (e == 0x7ff || u == (std::uint64_t{1} << 63)) return -1;
  // v = significand · 2^(e − 1075) (subnormals: e = 1, no implicit 1).
  std::uint64_t significand = u & ((std::uint64_t{1} << 52) - 1);
  if (e != 0) significand |= std::uint64_t{1} << 52;
  const int lowest = std::max(e, 1) - 1075 + std::countr_zero(significand);  // the lowest set bit's weight
  return std::max(0, -lowest);
}

// The exponent of the column's grid (every value k·2⁻ᵉ with |k| < 2⁵³), or -1 when it has none.
int column_grid(const std::vector<PoseBits>& bits, std::size_t col) noexcept {
  int grid = 0;
  for (const PoseBits& b : bits) {
    const int e = grid_exponent(b[col]);
    if (e < 0 || e > kMaxGridExponent) return -1;
    grid = std::max(grid, e);
  }
  for (const PoseBits& b : bits)
    if (!(std::abs(std::bit_cast<double>(b[col]) * power_of_two(grid)) < static_cast<double>(kMaxGridMultiple)))
      return -1;
  return grid;
}

std::uint64_t grid_multiple(std::uint64_t u, int grid) noexcept {
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::bit_cast<double>(u) * power_of_two(grid)));
}

// The residuals of grid column `col` extrapolated with `order` (Extrapolator<std::uint64_t>'s), into
// r: in integers the residual of order k at tick i is the backward difference of order min(k, i)
// (differences of the values before the chunk's first taken as 0), which push computes anyway.
template <int Order>
void grid_residuals_of(const std::vector<PoseBits>& bits, std::size_t col, int grid, std::vector<std::uint64_t>& r) {
  std::array<std::uint64_t, Order> d{};
  r.resize(bits.size());
  for (std::size_t i = 0; i < bits.size(); ++i) {
    std::uint64_t e = grid_multiple(bits[i][col], grid), early = e;
    for (std::size_t j = 0; j < static_cast<std::size_t>(Order); ++j) {
      const std::uint64_t next = e - d[j];
      d[j] = e;
      e = next;
      if (j + 1 == i) early = e;
    }
    r[i] = zigzag(i < static_cast<std::size_t>(Order) ? early : e);
  }
}

void grid_residuals(const std::vector<PoseBits>& bits, std::size_t col, int grid, int order,
                    std::vector<std::uint64_t>& r) {
  using Of = void (*)(const std::vector<PoseBits>&, std::size_t, int, std::vector<std::uint64_t>&);
  static constexpr Of kOf[kMaxOrder] = {grid_residuals_of<1>, grid_residuals_of<2>, grid_residuals_of<3>,
                                        grid_residuals_of<4>, grid_residuals_of<5>, grid_residuals_of<6>,
                                        grid_residuals_of<7>, grid_residuals_of<8>, grid_residuals_of<9>};
  kOf[order - 1](bits, col, grid, r);
}

// The order (1 … kMaxOrder) whose residuals have the fewest bits, and their total.
Choice best_grid_order(const std::vector<PoseBits>& bits, std::size_t col, int grid) {
  std::array<std::uint64_t, kMaxOrder + 1> cost{};
  Extrapolator<std::uint64_t> ex;
  for (const PoseBits& b : bits) {
    const std::uint64_t k = grid_multiple(b[col], grid);
    ex.each_prediction([&](int order, std::uint64_t p) {
      cost[static_cast<std::size_t>(order)] += static_cast<std::uint64_t>(std::bit_width(zigzag(k - p)));
    });
    ex.push(k);
  }
  return first_least(cost, kMaxOrder);
}

}  // namespace

std::uint64_t relative_bits(std::uint64_t u, std::uint64_t ref) noexcept { return zigzag(key64(u) - key64(ref)); }
std::uint64_t absolute_bits(std::uint64_t r, std::uint64_t ref) noexcept { return unkey64(key64(ref) + unzigzag(r)); }

std::uint8_t Cursor::u8() noexcept {
  if (p >= end) return ok = false, 0;
  return static_cast<std::uint8_t>(*p++);
}

std::uint64_t Cursor::u64() noexcept {
  if (end - p < 8) return ok = false, 0;
  const std::uint64_t v = get_u64(p);
  p += 8;
  return v;
}

std::uint64_t Cursor::varint() noexcept {
  std::uint64_t v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (p >= end) return ok = false, 0;
    const auto b = static_cast<std::uint8_t>(*p++);
    v |= static_cast<std::uint64_t>(b & 0x7fU) << shift;
    if (!(b & 0x80U)) {
      // The tenth byte may carry only the top bit of a 64-bit value.
      if (shift == 63 && b > 1) ok = false;
      return v;
    }
  }
  ok = false;
  return 0;
}

// Version 1 and 2 (FORMAT.md): x, y, z, qx, qy, qz with the integer extrapolation of order 1 … 3
// that needs the fewest bytes (one order byte each), qw from the unit norm; 8 byte planes each.
void encode_v2(const std::vector<PoseBits>& bits, std::string& raw) {
  const std::size_t n = bits.size();
  std::vector<std::uint64_t> r(n), best(n);
  for (const int f : kColumnOrder) {
    const auto col = static_cast<std::size_t>(f);
    if (col == kQw) {
      std::uint64_t prev = 0;
      for (std::size_t i = 0; i < n; ++i) {
        best[i] =
            zigzag(bits[i][kQw] - std::bit_cast<std::uint64_t>(unit_norm_w(bits[i], std::bit_cast<double>(prev))));
        prev = bits[i][kQw];
      }
      put_planes(raw, best, 8);
      continue;
    }
    long best_cost = -1;
    int best_order = 1;
    for (int order = 1; order <= 3; ++order) {
      std::uint64_t u1 = 0, u2 = 0, u3 = 0;
      long cost = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t u = bits[i][col];
        r[i] = zigzag(u - predict_bits(order, u1, u2, u3));
        cost += width_bytes(r[i]);
        u3 = u2, u2 = u1, u1 = u;
      }
      if (best_cost < 0 || cost < best_cost) best_cost = cost, best_order = order, best.swap(r);
    }
    raw.push_back(static_cast<char>(best_order));
    put_planes(raw, best, 8);
  }
}

bool decode_v2(Cursor& c, std::vector<PoseBits>& bits) {
  const std::size_t n = bits.size();
  std::vector<std::uint64_t> r;
  for (const int f : kColumnOrder) {
    const auto col = static_cast<std::size_t>(f);
    int order = 0;
    if (col != kQw) {
      order = c.u8();
      if (!c.ok || order < 1 || order > 3) return c.ok = false, false;
    }
    if (!get_planes(c, n, 8, r)) return false;
    std::uint64_t u1 = 0, u2 = 0, u3 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t pred = col == kQw
                                     ? std::bit_cast<std::uint64_t>(unit_norm_w(bits[i], std::bit_cast<double>(u1)))
                                     : predict_bits(order, u1, u2, u3);
      const std::uint64_t u = unzigzag(r[i]) + pred;
      bits[i][col] = u;
      u3 = u2, u2 = u1, u1 = u;
    }
  }
  return true;
}

namespace {

// How one column is written: as grid multiples (the order of their extrapolation and the grid's
// exponent) or in version 3's coding (float32 or not, and the predictor).
struct ColumnCoding {
  bool grid = false;
  int order = 0;
  int exponent = 0;
  bool f32 = false;
  int predictor = 0;
};
using Codings = std::array<ColumnCoding, 7>;  // by column, in PoseBits order

// What every build decides first, column by column: float32 or not, and the grid (-1: none).
struct ColumnFacts {
  std::array<bool, 7> f32{};
  std::array<int, 7> grid{};
};

ColumnFacts column_facts(const std::vector<PoseBits>& bits, bool grid_allowed) {
  ColumnFacts facts;
  for (std::size_t col = 0; col < 7; ++col) {
    facts.f32[col] = std::all_of(bits.begin(), bits.end(), [col](const PoseBits& b) { return float_exact(b[col]); });
    facts.grid[col] = grid_allowed ? column_grid(bits, col) : -1;
  }
  return facts;
}

// Column col's coding from the best of each: the grid only with strictly fewer bits.
ColumnCoding coding_of(const ColumnFacts& facts, std::size_t col, Choice grid, Choice v3) noexcept {
  if (facts.grid[col] >= 0 && grid.second < v3.second) return ColumnCoding{true, grid.first, facts.grid[col], false, 0};
  return ColumnCoding{false, 0, 0, facts.f32[col], v3.first};
}

// The scalar search (the build of every build but AVX-512), a column at a time. The grid coding first, when the column
// is on one: the version-3 search then stops as soon as no predictor can beat it (it wins only with strictly fewer
// bits).
Codings choose_codings_scalar(const std::vector<PoseBits>& bits, bool grid_allowed) {
  const ColumnFacts facts = column_facts(bits, grid_allowed);
  Codings out;
  for (std::size_t col = 0; col < 7; ++col) {
    const Choice grid = facts.grid[col] >= 0 ? best_grid_order(bits, col, facts.grid[col]) : kNoChoice;
    out[col] = coding_of(facts, col, grid, best_predictor(bits, col, facts.f32[col], grid.second));
  }
  return out;
}

#if SH_HAVE_SIMD_BUILDS
SH_AVX512_BEGIN

// The AVX-512 search: the seven columns side by side, one to a 64-bit lane (lane 7 idle), every
// lane the scalar search's operations in its order, so the totals are the same integers.
// Two differences of schedule, neither of outcome: the grid totals use that an integer
// extrapolation's residual of order k is the k-th backward difference (of order min(k, i) at
// tick i < 9), which push computes anyway; and the version-3 pass stops only once every column is
// beaten by its grid. A column the scalar search stops early has a final total above its grid's too,
// so the grid wins either way, and its predictor is never written.
constexpr __mmask8 kLanes = 0x7f;

[[gnu::always_inline, gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] inline __m512i bit_width_zigzag64(
    __m512i d) noexcept {
  const __m512i z = _mm512_xor_si512(_mm512_slli_epi64(d, 1), _mm512_srai_epi64(d, 63));
  return _mm512_sub_epi64(_mm512_set1_epi64(64), _mm512_lzcnt_epi64(z));
}

[[gnu::always_inline, gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] inline __m256i bit_width_zigzag32(
    __m256i d) noexcept {
  const __m256i z = _mm256_xor_si256(_mm256_slli_epi32(d, 1), _mm256_srai_epi32(d, 31));
  return _mm256_sub_epi32(_mm256_set1_epi32(32), _mm256_lzcnt_epi32(z));
}

[[gnu::always_inline, gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] inline __m512i key64_lanes(
    __m512i u) noexcept {
  return _mm512_xor_si512(u, _mm512_or_si512(_mm512_srai_epi64(u, 63), _mm512_set1_epi64(INT64_MIN)));
}

[[gnu::always_inline, gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] inline __m256i key32_lanes(
    __m512d v) noexcept {
  const __m256i u = _mm256_castps_si256(_mm512_cvtpd_ps(v));
  return _mm256_xor_si256(u, _mm256_or_si256(_mm256_srai_epi32(u, 31), _mm256_set1_epi32(INT32_MIN)));
}

// A tick's grid multiples, lane by lane as grid_multiple (scale: 2^exponent, 0 off a grid).
[[gnu::always_inline, gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] inline __m512i grid_multiples(
    const PoseBits& tick, __m512d scale) noexcept {
  return _mm512_cvttpd_epi64(_mm512_mul_pd(_mm512_maskz_loadu_pd(kLanes, tick.data()), scale));
}

// Every column's grid totals, costs[col][order] (columns off a grid: ignored lanes).
[[gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] void grid_costs_avx512(
    const std::vector<PoseBits>& bits, const ColumnFacts& facts,
    std::array<std::array<std::uint64_t, kMaxOrder + 1>, 7>& costs) noexcept {
  alignas(64) double scale[8] = {};
  for (std::size_t col = 0; col < 7; ++col)
    if (facts.grid[col] >= 0) scale[col] = power_of_two(facts.grid[col]);
  const __m512d sc = _mm512_load_pd(scale);
  __m512i d[kMaxOrder], cost[kMaxOrder];
  for (std::size_t j = 0; j < kMaxOrder; ++j) d[j] = cost[j] = _mm512_setzero_si512();
  const std::size_t n = bits.size(), head = std::min<std::size_t>(n, kMaxOrder);
  // The first ticks: order k's residual is the difference of order min(k, i).
  for (std::size_t i = 0; i < head; ++i) {
    __m512i e[kMaxOrder + 1];
    e[0] = grid_multiples(bits[i], sc);
    for (std::size_t j = 0; j < kMaxOrder; ++j) {
      e[j + 1] = _mm512_sub_epi64(e[j], d[j]);
      d[j] = e[j];
    }
    for (std::size_t k = 1; k <= kMaxOrder; ++k)
      cost[k - 1] = _mm512_add_epi64(cost[k - 1], bit_width_zigzag64(e[std::min(k, i)]));
  }
  for (std::size_t i = head; i < n; ++i) {
    __m512i e = grid_multiples(bits[i], sc);
    for (std::size_t j = 0; j < kMaxOrder; ++j) {
      const __m512i next = _mm512_sub_epi64(e, d[j]);
      d[j] = e;
      e = next;
      cost[j] = _mm512_add_epi64(cost[j], bit_width_zigzag64(e));
    }
  }
  for (std::size_t k = 0; k < kMaxOrder; ++k) {
    alignas(64) std::uint64_t lane[8];
    _mm512_store_si512(lane, cost[k]);
    for (std::size_t col = 0; col < 7; ++col) costs[col][k + 1] = lane[col];
  }
}

// Every column's version-3 totals, costs[col][predictor]; false when the pass stopped because
// every column's least total so far exceeds beaten_by[col].
[[gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] bool v3_costs_avx512(
    const std::vector<PoseBits>& bits, const ColumnFacts& facts, const std::array<std::uint64_t, 7>& beaten_by,
    std::array<std::array<std::uint64_t, kUnitNorm + 1>, 7>& costs) noexcept {
  __mmask8 m32 = 0;
  for (std::size_t col = 0; col < 7; ++col)
    if (facts.f32[col]) m32 = static_cast<__mmask8>(m32 | (1U << col));
  const auto m64 = static_cast<__mmask8>(kLanes & ~m32);
  const __m512d magnitude = _mm512_castsi512_pd(_mm512_set1_epi64(INT64_MAX));
  const __m512d float_max = _mm512_set1_pd(static_cast<double>(std::numeric_limits<float>::max()));
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const __m512i beaten = _mm512_maskz_loadu_epi64(kLanes, beaten_by.data());
  __m512d d[kMaxOrder];
  __m512i cost[kMaxOrder];
  for (std::size_t j = 0; j < kMaxOrder; ++j) d[j] = _mm512_setzero_pd(), cost[j] = _mm512_setzero_si512();
  // The unit-norm predictor of qw, one lane's worth: scalar beside the lanes.
  const bool qw32 = facts.f32[kQw];
  std::uint64_t unit_norm_cost = 0;
  double prev_w = 0.0;
  constexpr std::size_t kCheckEvery = 64;  // as the scalar search's
  bool finished = true;
  int seen = 0;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    const PoseBits& tick = bits[i];
    const __m512d v = _mm512_maskz_loadu_pd(kLanes, tick.data());
    const __m256i key32 = key32_lanes(v);
    const __m512i key64 = key64_lanes(_mm512_castpd_si512(v));
    __m512d p = _mm512_setzero_pd();
    for (int k = 1; k <= kMaxOrder; ++k) {
      if (k <= seen) p = _mm512_add_pd(p, d[static_cast<std::size_t>(k - 1)]);
      const __m512d size = _mm512_and_pd(p, magnitude);
      __m512i width = _mm512_setzero_si512();
      if (m32) {
        const __m512d q = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(size, float_max, _CMP_LE_OQ), p);
        width = _mm512_cvtepu32_epi64(bit_width_zigzag32(_mm256_sub_epi32(key32, key32_lanes(q))));
      }
      if (m64) {
        const __m512d q = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(size, inf, _CMP_LT_OQ), p);
        width = _mm512_mask_mov_epi64(width, m64,
                                      bit_width_zigzag64(_mm512_sub_epi64(key64, key64_lanes(_mm512_castpd_si512(q)))));
      }
      cost[static_cast<std::size_t>(k - 1)] = _mm512_add_epi64(cost[static_cast<std::size_t>(k - 1)], width);
    }
    unit_norm_cost += static_cast<std::uint64_t>(
        std::bit_width(residual(value_key(tick[kQw], qw32), prediction_key(unit_norm_w(tick, prev_w), qw32), qw32)));
    prev_w = std::bit_cast<double>(tick[kQw]);
    __m512d cur = v;
    for (std::size_t j = 0; j < kMaxOrder; ++j) {
      const __m512d next = _mm512_sub_pd(cur, d[j]);
      d[j] = cur;
      cur = next;
    }
    seen = std::min(seen + 1, kMaxOrder);
    if ((i + 1) % kCheckEvery == 0) {
      __m512i least = cost[0];
      for (std::size_t k = 1; k < kMaxOrder; ++k) least = _mm512_min_epu64(least, cost[k]);
      least = _mm512_mask_min_epu64(least, 1U << kQw, least, _mm512_set1_epi64(static_cast<long long>(unit_norm_cost)));
      if (_mm512_mask_cmpgt_epu64_mask(kLanes, least, beaten) == kLanes) {
        finished = false;
        break;
      }
    }
  }
  for (std::size_t k = 0; k < kMaxOrder; ++k) {
    alignas(64) std::uint64_t lane[8];
    _mm512_store_si512(lane, cost[k]);
    for (std::size_t col = 0; col < 7; ++col) costs[col][k + 1] = lane[col];
  }
  costs[kQw][kUnitNorm] = unit_norm_cost;
  return finished;
}

Codings choose_codings_avx512(const std::vector<PoseBits>& bits, bool grid_allowed) {
  const ColumnFacts facts = column_facts(bits, grid_allowed);
  const bool any_grid = std::any_of(facts.grid.begin(), facts.grid.end(), [](int g) { return g >= 0; });
  std::array<std::array<std::uint64_t, kMaxOrder + 1>, 7> grid_costs{};
  if (any_grid) grid_costs_avx512(bits, facts, grid_costs);
  std::array<Choice, 7> grid_best{};
  std::array<std::uint64_t, 7> beaten_by{};
  for (std::size_t col = 0; col < 7; ++col) {
    grid_best[col] = facts.grid[col] >= 0 ? first_least(grid_costs[col], kMaxOrder) : kNoChoice;
    beaten_by[col] = grid_best[col].second;
  }
  std::array<std::array<std::uint64_t, kUnitNorm + 1>, 7> costs{};
  const bool finished = v3_costs_avx512(bits, facts, beaten_by, costs);
  Codings out;
  for (std::size_t col = 0; col < 7; ++col) {
    // Stopped: every column's grid wins.
    const Choice v3 = finished ? first_least(costs[col], col == kQw ? kUnitNorm : kMaxOrder) : kNoChoice;
    out[col] = coding_of(facts, col, grid_best[col], v3);
  }
  return out;
}

SH_AVX512_END
#endif

Codings choose_codings(const std::vector<PoseBits>& bits, bool grid_allowed, SimdBuild build) {
#if SH_HAVE_SIMD_BUILDS
  if (build == SimdBuild::Avx512) return choose_codings_avx512(bits, grid_allowed);
#endif
  static_cast<void>(build);
  return choose_codings_scalar(bits, grid_allowed);
}

}  // namespace

// Version 3 (FORMAT.md): per column one code byte (0x10 = float32 | predictor 1 … 10), then the
// residuals as 4 (float32) or 8 byte planes. The predictor is the one whose residuals have the
// fewest bits in total; float32 whenever every value of the column is a float32. Version 4 adds
// the grid code (0x20 | order, then the grid's exponent): the column's values as integer
// multiples of 2⁻ᵉ, taken when its residuals have fewer bits than the version-3 ones.
void encode_v3(const std::vector<PoseBits>& bits, std::string& raw, bool grid_allowed, SimdBuild build) {
  const Codings codings = choose_codings(bits, grid_allowed, build);
  std::vector<std::uint64_t> r;
  for (const int f : kColumnOrder) {
    const auto col = static_cast<std::size_t>(f);
    const ColumnCoding& c = codings[col];
    if (c.grid) {
      grid_residuals(bits, col, c.exponent, c.order, r);
      raw.push_back(static_cast<char>(kGrid | c.order));
      raw.push_back(static_cast<char>(c.exponent));
      put_planes(raw, r, 8);
      continue;
    }
    column_residuals(bits, col, c.predictor, c.f32, r);
    raw.push_back(static_cast<char>((c.f32 ? kFloat32 : 0) | c.predictor));
    put_planes(raw, r, c.f32 ? 4 : 8);
  }
}

bool decode_v3(Cursor& c, std::vector<PoseBits>& bits, bool grid_allowed) {
  std::vector<std::uint64_t> r;
  for (const int f : kColumnOrder) {
    const auto col = static_cast<std::size_t>(f);
    const std::uint8_t code = c.u8();
    if (!c.ok) return false;
    if (grid_allowed && (code & kGrid) != 0) {
      const int order = code & 0x0f;
      const int grid = c.u8();
      if (!c.ok || (code & 0xd0) != 0 || order < 1 || order > kMaxOrder || grid > kMaxGridExponent)
        return c.ok = false, false;
      if (!get_planes(c, bits.size(), 8, r)) return false;
      Extrapolator<std::uint64_t> ex(order);
      for (std::size_t i = 0; i < bits.size(); ++i) {
        const std::uint64_t k = unzigzag(r[i]) + ex.predict(order);
        const auto m = static_cast<std::int64_t>(k);
        // A multiple the writer cannot have written: the value would not be k·2⁻ᵉ exactly.
        if (m <= -kMaxGridMultiple || m >= kMaxGridMultiple) return c.ok = false, false;
        bits[i][col] = std::bit_cast<std::uint64_t>(static_cast<double>(m) * power_of_two(-grid));
        ex.push(k);
      }
      continue;
    }
    const bool f32 = (code & kFloat32) != 0;
    const int predictor = code & 0x0f;
    if ((code & 0xe0) != 0 || predictor < 1 || predictor > (col == kQw ? kUnitNorm : kMaxOrder))
      return c.ok = false, false;
    if (!get_planes(c, bits.size(), f32 ? 4 : 8, r)) return false;
    ColumnPredictor pr(predictor);
    for (std::size_t i = 0; i < bits.size(); ++i) {
      const std::uint64_t u = value_bits(r[i], prediction_key(pr.predict(predictor, bits[i]), f32), f32);
      bits[i][col] = u;
      pr.push(std::bit_cast<double>(u));
    }
  }
  return true;
}

}  // namespace sh::pose_codec
