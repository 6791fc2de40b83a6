#pragma once
/// Williams designs: Latin squares balanced for first-order carry-over (Williams 1949), for
/// ordering the methods of a within-subject experiment (protocol.hpp, order = "williams").
#include <vector>

namespace sh {

/// A Williams design for n treatments (n ≥ 1; ProgramError otherwise): n rows for even n, 2n for
/// odd n; each row a permutation of 0..n-1; each treatment once in each position per n rows
/// (even) / 2n rows (odd: rows 0..n-1 and rows n..2n-1 are each a Latin square), and every
/// ordered pair of distinct treatments adjacent equally often over all rows (once for even n,
/// twice for odd n).
///
/// Construction: the first row is 0, 1, n−1, 2, n−2, 3, …; row i adds i to every entry (mod n).
/// For odd n that square alone is not balanced, so the rows n..2n−1 are its rows reversed.
std::vector<std::vector<int>> williams_design(int n);

}  // namespace sh
