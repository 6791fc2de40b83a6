#include "pose_codec.hpp"

#include "steadyhand/base/power_of_two.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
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
  std::size_t at = raw.size();
  raw.resize(at + static_cast<std::size_t>(width) * r.size());
  for (int byte = 0; byte < width; ++byte)
    for (const std::uint64_t v : r) raw[at++] = static_cast<char>((v >> (8 * byte)) & 0xffU);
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

// The predictor (1 … kMaxOrder, or kUnitNorm for qw) whose residuals in column `col` have the
// fewest bits in total, and that total: one pass that tries them all. A total only grows, so once
// every predictor's total so far exceeds `beaten_by` (the bits of another coding of the column),
// none can end below it: the pass stops there and says so with predictor 0.
std::pair<int, std::uint64_t> best_predictor(const std::vector<PoseBits>& bits, std::size_t col, bool f32,
                                             std::uint64_t beaten_by) {
  std::array<std::uint64_t, kUnitNorm + 1> cost{};
  ColumnPredictor pr(kMaxOrder);
  const int last = col == kQw ? kUnitNorm : kMaxOrder;
  const auto least = [&] { return std::min_element(cost.begin() + 1, cost.begin() + last + 1); };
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
      if (const std::uint64_t so_far = *least(); so_far > beaten_by) return {0, so_far};
  }
  const auto best = least();
  return {static_cast<int>(best - cost.begin()), *best};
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

// The order (1 … kMaxOrder) whose residuals have the fewest bits, and their total.
std::pair<int, std::uint64_t> best_grid_order(const std::vector<PoseBits>& bits, std::size_t col, int grid) {
  std::array<std::uint64_t, kMaxOrder + 1> cost{};
  Extrapolator<std::uint64_t> ex;
  for (const PoseBits& b : bits) {
    const std::uint64_t k = grid_multiple(b[col], grid);
    ex.each_prediction([&](int order, std::uint64_t p) {
      cost[static_cast<std::size_t>(order)] += static_cast<std::uint64_t>(std::bit_width(zigzag(k - p)));
    });
    ex.push(k);
  }
  const auto best = std::min_element(cost.begin() + 1, cost.end());
  return {static_cast<int>(best - cost.begin()), *best};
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

// Version 3 (FORMAT.md): per column one code byte (0x10 = float32 | predictor 1 … 10), then the
// residuals as 4 (float32) or 8 byte planes. The predictor is the one whose residuals have the
// fewest bits in total; float32 whenever every value of the column is a float32. Version 4 adds
// the grid code (0x20 | order, then the grid's exponent): the column's values as integer
// multiples of 2⁻ᵉ, taken when its residuals have fewer bits than the version-3 ones.
void encode_v3(const std::vector<PoseBits>& bits, std::string& raw, bool grid_allowed) {
  std::vector<std::uint64_t> r;
  for (const int f : kColumnOrder) {
    const auto col = static_cast<std::size_t>(f);
    const bool f32 = std::all_of(bits.begin(), bits.end(), [col](const PoseBits& b) { return float_exact(b[col]); });
    // The grid coding first, when the column is on one: the version-3 search then stops as soon
    // as no predictor can beat it (it wins only with strictly fewer bits).
    const int grid = grid_allowed ? column_grid(bits, col) : -1;
    const auto [order, grid_cost] =
        grid >= 0 ? best_grid_order(bits, col, grid) : std::pair<int, std::uint64_t>{0, ~std::uint64_t{0}};
    const auto [predictor, cost] = best_predictor(bits, col, f32, grid_cost);
    if (grid >= 0 && grid_cost < cost) {
      Extrapolator<std::uint64_t> ex(order);
      r.resize(bits.size());
      for (std::size_t i = 0; i < bits.size(); ++i) {
        const std::uint64_t k = grid_multiple(bits[i][col], grid);
        r[i] = zigzag(k - ex.predict(order));
        ex.push(k);
      }
      raw.push_back(static_cast<char>(kGrid | order));
      raw.push_back(static_cast<char>(grid));
      put_planes(raw, r, 8);
      continue;
    }
    column_residuals(bits, col, predictor, f32, r);
    raw.push_back(static_cast<char>((f32 ? kFloat32 : 0) | predictor));
    put_planes(raw, r, f32 ? 4 : 8);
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
