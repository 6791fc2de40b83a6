#include "steadyhand/study/williams.hpp"

#include "steadyhand/base/errors.hpp"

#include <string>

namespace sh {

std::vector<std::vector<int>> williams_design(int n) {
  SH_DEMAND(n >= 1, "needs at least 1 treatment, not " + std::to_string(n));
  // The first row takes from both ends in turn: 0, 1, n−1, 2, n−2, … Its successive differences
  // (mod n) are 1, −2, 3, −4, …, all distinct for even n, which is what balances the cyclic square.
  std::vector<int> first;
  for (int k = 0; k < n; ++k) first.push_back(k % 2 == 1 ? (k + 1) / 2 : (n - k / 2) % n);
  std::vector<std::vector<int>> rows;
  for (int i = 0; i < n; ++i) {
    std::vector<int> row;
    for (int t : first) row.push_back((t + i) % n);
    rows.push_back(std::move(row));
  }
  if (n % 2 == 1)
    for (int i = 0; i < n; ++i) {
      const std::vector<int> row = rows[static_cast<std::size_t>(i)];  // a copy: emplace_back may reallocate
      rows.emplace_back(row.rbegin(), row.rend());
    }
  return rows;
}

}  // namespace sh
