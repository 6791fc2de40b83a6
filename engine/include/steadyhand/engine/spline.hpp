#pragma once
/// Cardinal splines (Catmull–Rom family) through K ≥ 2 control points, open curve.
///
/// The curve parameter u runs over [0, K−1]; the piece i ∈ [0, K−2] joins P_i (u = i) and P_{i+1}
/// (u = i + 1) as a cubic Hermite curve with end tangents (d/du)
///   m_i = (1 − tension)/2 · (P_{i+1} − P_{i−1}),
/// so tension 0 is the Catmull–Rom spline and tension 1 stops at every control point.
/// Ends are padded by REFLECTION: P_{−1} = 2P_0 − P_1 and P_K = 2P_{K−1} − P_{K−2}, so that
/// m_0 = (1 − tension)(P_1 − P_0), and collinear evenly spaced points give a straight line
/// (at uniform speed for tension 0) right to the ends.
/// Lengths in mm; derivatives in mm per unit of u.
#include "steadyhand/constraints/types.hpp"

#include <span>

namespace sh {

/// Position at parameter u (clamped to [0, K−1]). Requires ctrl.size() ≥ 2.
Vec3 spline_position(std::span<const Vec3> ctrl, double tension, double u) noexcept;

/// dP/du at parameter u (clamped to [0, K−1]); at an interior control point the two pieces agree.
Vec3 spline_derivative(std::span<const Vec3> ctrl, double tension, double u) noexcept;

/// Samples the curve at out.size() parameters evenly spaced in u from 0 to K−1 inclusive
/// (u_j = j·(K−1)/(n−1)); out.size() ≥ 2. Writes into `out` only: no allocation.
void spline_sample(std::span<const Vec3> ctrl, double tension, std::span<Vec3> out) noexcept;

/// Piece i of the spline as a cubic in its local parameter s ∈ [0, 1], a + b s + c s² + d s³ (the
/// Hermite form expanded; b = m_i), with its end point p1 = P_{i+1}. Every function of this header
/// evaluates a piece through it, so a sample computed alone has the bits spline_sample gives it.
struct SplinePiece {
  Vec3 a, b, c, d;  ///< mm
  Vec3 p1;          ///< P_{i+1}, mm: the value at s = 1, exactly
};

/// Piece i ∈ [0, K−2] of the spline through ctrl (K ≥ 2).
SplinePiece spline_piece(std::span<const Vec3> ctrl, double tension, int i) noexcept;

/// The parameter of sample j of an n-sample sampling of a K-point spline, as spline_sample
/// computes it: u_j = j·(K−1)/(n−1), clamped to [0, K−1].
double spline_sample_u(int j, int control_points, int n) noexcept;

/// The piece that holds u (clamped as spline_position clamps it): floor(u), at most K−2.
int spline_piece_of(double u, int control_points) noexcept;

/// Sample j of an n-sample sampling, with the bits spline_sample writes at out[j]: the end control
/// points at j = 0 and j = n−1, else `piece` (which must be piece spline_piece_of(u_j)) at
/// u_j − its index `i`.
Vec3 spline_sample_at(std::span<const Vec3> ctrl, const SplinePiece& piece, int i, int j, int n) noexcept;

/// The piece at each local parameter s[m] ∈ [0, 1] into out[m], by the Horner step every function
/// here uses (exactly p1 at s = 1): with s[m] = spline_sample_u(j, K, n) − i for samples j on
/// piece i, spline_sample_at's bits.
void spline_piece_at_each(const SplinePiece& piece, std::span<const double> s, std::span<Vec3> out) noexcept;

}  // namespace sh
