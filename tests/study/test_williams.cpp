// Williams designs, and the protocol's Williams order: every method equally often in each period
// and every ordered pair of methods equally often adjacent.
#include "steadyhand/study/williams.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/study/protocol.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace sh {
namespace {

using Design = std::vector<std::vector<int>>;

// count[t][pos]: how often treatment t is at position pos over rows [from, to).
std::vector<std::vector<int>> position_counts(const Design& d, std::size_t from, std::size_t to, int n) {
  std::vector<std::vector<int>> c(static_cast<std::size_t>(n), std::vector<int>(static_cast<std::size_t>(n), 0));
  for (std::size_t r = from; r < to; ++r)
    for (std::size_t pos = 0; pos < d[r].size(); ++pos) ++c[static_cast<std::size_t>(d[r][pos])][pos];
  return c;
}

// adjacent[a][b]: how often b follows a directly, over all rows.
std::vector<std::vector<int>> adjacency_counts(const Design& d, int n) {
  std::vector<std::vector<int>> c(static_cast<std::size_t>(n), std::vector<int>(static_cast<std::size_t>(n), 0));
  for (const std::vector<int>& row : d)
    for (std::size_t i = 1; i < row.size(); ++i)
      ++c[static_cast<std::size_t>(row[i - 1])][static_cast<std::size_t>(row[i])];
  return c;
}

TEST(Williams, EachRowIsAPermutationAndTheDesignIsBalanced) {
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Design d = williams_design(n);
    const std::size_t rows = n % 2 == 0 ? static_cast<std::size_t>(n) : 2 * static_cast<std::size_t>(n);
    ASSERT_EQ(d.size(), rows);
    for (const std::vector<int>& row : d) {
      std::vector<int> sorted = row;
      std::sort(sorted.begin(), sorted.end());
      std::vector<int> identity(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) identity[static_cast<std::size_t>(i)] = i;
      EXPECT_EQ(sorted, identity);
    }
    // Each block of n rows is a Latin square: every treatment once in each position.
    for (std::size_t from = 0; from < rows; from += static_cast<std::size_t>(n))
      for (const std::vector<int>& per_position : position_counts(d, from, from + static_cast<std::size_t>(n), n))
        for (int c : per_position) EXPECT_EQ(c, 1);
    // Every ordered pair of distinct treatments adjacent equally often: once (even n), twice (odd n).
    const std::vector<std::vector<int>> adj = adjacency_counts(d, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        EXPECT_EQ(adj[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)], a == b ? 0 : (n % 2 == 0 ? 1 : 2))
            << a << " then " << b;
  }
}

TEST(Williams, TheTextbookSquares) {
  EXPECT_EQ(williams_design(2), (Design{{0, 1}, {1, 0}}));
  EXPECT_EQ(williams_design(4), (Design{{0, 1, 3, 2}, {1, 2, 0, 3}, {2, 3, 1, 0}, {3, 0, 2, 1}}));
  EXPECT_EQ(williams_design(3), (Design{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}, {0, 2, 1}, {1, 0, 2}}));
  EXPECT_EQ(williams_design(6)[0], (std::vector<int>{0, 1, 5, 2, 4, 3}));
  EXPECT_THROW(williams_design(0), ProgramError);
}

Protocol williams_protocol() {
  Protocol p;
  p.name = "w";
  p.order = OrderMode::Williams;
  p.seed = 11;
  p.test.pathways = {"1", "2", "3", "4", "5", "6"};
  p.test.methods = {kAllMethods.begin(), kAllMethods.end()};
  return p;
}

TEST(Williams, TenEnrolmentsBalanceThePaperMethodsOverPeriodsAndCarryOver) {
  const Protocol p = williams_protocol();
  std::map<std::pair<int, Method>, int> in_period;    // (period, method) -> participants
  std::map<std::pair<Method, Method>, int> adjacent;  // (method, the next period's method) -> participants
  for (int e = 0; e < 10; ++e) {
    const std::vector<ScheduledRun> runs = draw_test_order(p, e);
    ASSERT_EQ(runs.size(), 30u);
    // Five periods of six runs: one method each, every pathway once within it.
    std::vector<Method> periods;
    for (std::size_t k = 0; k < 5; ++k) {
      std::set<std::string> pathways;
      for (std::size_t i = 6 * k; i < 6 * k + 6; ++i) {
        EXPECT_EQ(runs[i].method, runs[6 * k].method) << "enrolment " << e << " run " << i + 1;
        EXPECT_EQ(runs[i].index, static_cast<int>(i) + 1);
        pathways.insert(runs[i].pathway);
      }
      EXPECT_EQ(pathways.size(), 6u);
      periods.push_back(runs[6 * k].method);
      ++in_period[{static_cast<int>(k), runs[6 * k].method}];
    }
    for (std::size_t k = 1; k < periods.size(); ++k) ++adjacent[{periods[k - 1], periods[k]}];
  }
  for (int k = 0; k < 5; ++k)
    for (Method m : kAllMethods) EXPECT_EQ((in_period[{k, m}]), 2) << "period " << k << " " << method_name(m);
  int pairs = 0;
  for (Method a : kAllMethods)
    for (Method b : kAllMethods)
      if (a != b) {
        EXPECT_EQ((adjacent[{a, b}]), 2) << method_name(a) << " then " << method_name(b);
        ++pairs;
      }
  EXPECT_EQ(pairs, 20);
  EXPECT_EQ(adjacent.size(), 20u);  // never a method after itself
}

TEST(Williams, TheRowRepeatsEveryRowsEnrolmentsWithItsOwnPathwayOrder) {
  const Protocol p = williams_protocol();
  const auto methods = [&](int e) {
    std::vector<Method> m;
    for (const ScheduledRun& r : draw_test_order(p, e)) m.push_back(r.method);
    return m;
  };
  const auto pathways = [&](int e) {
    std::vector<std::string> w;
    for (const ScheduledRun& r : draw_test_order(p, e)) w.push_back(r.pathway);
    return w;
  };
  EXPECT_EQ(methods(0), methods(10));  // 2 × 5 rows for the 5 methods
  EXPECT_NE(methods(0), methods(1));
  EXPECT_NE(pathways(0), pathways(10));  // the seed rule still gives each participant their own
  EXPECT_EQ(pathways(3), pathways(3));
  // The pathways are shuffled period by period, not once for the whole block.
  const std::vector<std::string> w = pathways(0);
  bool differ = false;
  for (std::size_t k = 1; k < 5; ++k)
    differ |= !std::equal(w.begin(), w.begin() + 6, w.begin() + 6 * static_cast<std::ptrdiff_t>(k));
  EXPECT_TRUE(differ);
}

TEST(Williams, AWilliamsProtocolOrdersItsListedMethodsByTheRow) {
  const Protocol p = parse_protocol(
      "name = \"w\"\norder = \"williams\"\n[test]\npathways = [1, 2]\nmethods = [\"UC\", \"FC6\", \"DFC6\", "
      "\"DFC3T\"]\n",
      "w.toml");
  EXPECT_EQ(p.order, OrderMode::Williams);
  EXPECT_EQ(order_mode_name(p.order), "williams");
  // 4 methods: 4 rows; the first row is 0, 1, 3, 2 over the listed methods.
  const std::vector<ScheduledRun> runs = draw_test_order(p, 0);
  ASSERT_EQ(runs.size(), 8u);
  const std::vector<Method> expected = {Method::UC,    Method::UC,    Method::FC6,  Method::FC6,
                                        Method::DFC3T, Method::DFC3T, Method::DFC6, Method::DFC6};
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].method, expected[i]) << i;
}

}  // namespace
}  // namespace sh
