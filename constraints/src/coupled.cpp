#include "steadyhand/constraints/coupled.hpp"

#include <algorithm>
#include <cmath>

namespace sh {

namespace {

// One block in its half-plane through the axis p̂ and the candidate, in energy units (√σ times mm
// or rad): axial part a, perpendicular part b ≥ 0, and the slope da/dα of the axial part of the
// projection. Cone and ball are symmetric about p̂, so the projection stays in that half-plane.
struct Section {
  double a = 0.0;
  double b = 0.0;
  double slope = 0.0;
  ConeCase branch = ConeCase::Zero;
};

// The closed form of project_cone (eqs 15-16) in the half-plane: the same branches, the same tests.
Section project_section(double alpha, double gamma, double radius, const ConeAngle& c) noexcept {
  if (alpha == 0.0 && gamma == 0.0) return {0.0, 0.0, 1.0, ConeCase::Inside};
  if (gamma * c.cos_theta <= alpha * c.sin_theta) {
    const double n = std::sqrt(alpha * alpha + gamma * gamma);
    if (n <= radius) return {alpha, gamma, 1.0, ConeCase::Inside};
    return {radius * alpha / n, radius * gamma / n, radius * gamma * gamma / (n * n * n), ConeCase::Truncated};
  }
  if (gamma == 0.0) return {0.0, 0.0, 0.0, ConeCase::Zero};
  const double s = alpha * c.cos_theta + gamma * c.sin_theta;
  if (s <= 0.0) return {0.0, 0.0, 0.0, ConeCase::Zero};
  if (s < radius) return {s * c.cos_theta, s * c.sin_theta, c.cos_theta * c.cos_theta, ConeCase::Edge};
  return {radius * c.cos_theta, radius * c.sin_theta, 0.0, ConeCase::Edge};
}

// A block's candidate split along its axis, ready to be shifted along it.
struct Block {
  Vec3 axis = Vec3::Zero();      // p̂
  Vec3 perp_dir = Vec3::Zero();  // unit part of z_c perpendicular to p̂ (zero when there is none)
  double scale = 1.0;            // √σ0: energy units per mm (or rad)
  double alpha = 0.0;            // axial part of the candidate, energy units
  double gamma = 0.0;            // perpendicular length of the candidate, energy units
  double radius = 0.0;           // the Coulomb radius, energy units

  Block(const Vec3& zc, const Vec3& p, double sigma0, double css) noexcept
      : axis(p.normalized()), scale(std::sqrt(sigma0)), radius(scale * css) {
    const double along = zc.dot(axis);
    const Vec3 perp = zc - along * axis;
    const double pn = perp.norm();
    if (pn > 0.0) perp_dir = perp / pn;
    alpha = scale * along;
    gamma = scale * pn;
  }
  Section at(double shift, const ConeAngle& c) const noexcept {
    return project_section(alpha + shift, gamma, radius, c);
  }
  Vec3 point(const Section& s) const noexcept { return (s.a * axis + s.b * perp_dir) / scale; }
};

// The active wedge face c1·a_up = c2·a_down: its multiplier μ ≥ 0 moves the candidate by μ along the
// face's normal, up the axis of one block (c1 μ) and down the other's (−c2 μ). g(μ) = c1 a_up − c2 a_down
// is continuous and nondecreasing (a projection is monotone), negative at 0, positive for large μ:
// Newton's method, kept inside a bracket by bisection.
double face_multiplier(const Block& up, double c1, const Block& down, double c2, const ConeAngle& c) noexcept {
  const auto g = [&](double mu, double& slope) {
    const Section u = up.at(c1 * mu, c), d = down.at(-c2 * mu, c);
    slope = c1 * c1 * u.slope + c2 * c2 * d.slope;
    return c1 * u.a - c2 * d.a;
  };
  double slope = 0.0;
  double hi = (up.radius + down.radius + std::fabs(up.alpha) + std::fabs(down.alpha) + up.gamma + down.gamma) /
              std::min(c1, c2);
  for (int i = 0; i < 64 && g(hi, slope) < 0.0; ++i) hi *= 2.0;
  double lo = 0.0, mu = 0.0;
  double gv = g(mu, slope);
  for (int i = 0; i < 100 && gv != 0.0; ++i) {
    double next = slope > 0.0 ? mu - gv / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool converged = std::fabs(next - mu) <= 1e-15 * next || !(hi - lo > 1e-15 * hi);
    mu = next;
    gv = g(mu, slope);
    if (gv < 0.0) lo = mu;
    if (gv > 0.0) hi = mu;
    if (converged) break;
  }
  return mu;
}

// A rounding guard. The projection onto a set that contains 0 satisfies ⟨z, z_c − z⟩_M ≥ 0, which
// is all the dissipation inequality needs; rounding (a root found to the last bit, a section
// rebuilt in 3-D) can break it by an ulp. Then z is scaled towards 0, which keeps it in K.
void keep_dissipative(const CoupledSet& k, const Vec3& zt_c, const Vec3& zr_c, Vec3& zt, Vec3& zr) noexcept {
  const double zz = k.sigma_t0 * zt.squaredNorm() + k.sigma_r0 * zr.squaredNorm();
  const double zc = k.sigma_t0 * zt.dot(zt_c) + k.sigma_r0 * zr.dot(zr_c);
  if (zc >= zz * (1.0 + 1e-12)) return;
  const double scale = zc > 0.0 ? (zc / zz) * (1.0 - 1e-12) : 0.0;
  zt *= scale;
  zr *= scale;
}

}  // namespace

CoupledProjection project_coupled(const Vec3& zt_c, const Vec3& zr_c, const CoupledSet& k) noexcept {
  // The per-block projections (DFC6); they are the answer whenever they already lie in the wedge.
  const ConeProjection t = project_cone(zt_c, k.p_t, k.cone, k.zt_css);
  const ConeProjection r = project_cone(zr_c, k.p_r, k.cone, k.zr_css);
  CoupledProjection out{t.z, r.z, t.branch, r.branch, false};
  if (!(k.coupling > 0.0) || !(k.p_t.norm() >= kMinPenetration) || !(k.p_r.norm() >= kMinPenetration)) return out;

  const Block bt(zt_c, k.p_t, k.sigma_t0, k.zt_css);
  const Block br(zr_c, k.p_r, k.sigma_r0, k.zr_css);
  // The wedge in energy units: κ A_t ≤ λ A_r and κ λ A_r ≤ A_t, with λ = ℓ √(σ_t0/σ_r0).
  const double lambda = k.length * bt.scale / br.scale;
  const double at = bt.scale * t.z.dot(bt.axis), ar = br.scale * r.z.dot(br.axis);
  const bool raise_r = lambda * ar < k.coupling * at;
  if (!raise_r && !(at < k.coupling * lambda * ar)) return out;

  // Exactly one face is violated (both would need a_t = a_r = 0), and the projection onto
  // (C_t × C_r) ∩ {that face} lies within the other face: one multiplier.
  const Block& up = raise_r ? br : bt;
  const Block& down = raise_r ? bt : br;
  const double c1 = raise_r ? lambda : 1.0;
  const double c2 = raise_r ? k.coupling : k.coupling * lambda;
  const double mu = face_multiplier(up, c1, down, c2, k.cone);
  const Section su = up.at(c1 * mu, k.cone), sd = down.at(-c2 * mu, k.cone);
  const Section& st = raise_r ? sd : su;
  const Section& sr = raise_r ? su : sd;
  out = {bt.point(st), br.point(sr), st.branch, sr.branch, true};
  keep_dissipative(k, zt_c, zr_c, out.z_t, out.z_r);
  return out;
}

bool in_coupled_set(const Vec3& z_t, const Vec3& z_r, const CoupledSet& k, double tol) noexcept {
  const auto in_cone = [&](const Vec3& z, const Vec3& p, double css) {
    if (!(p.norm() >= kMinPenetration)) return z.norm() <= tol;
    const Vec3 ph = p.normalized();
    const double a = z.dot(ph);
    return z.norm() <= css + tol && (z - a * ph).norm() * k.cone.cos_theta <= a * k.cone.sin_theta + tol;
  };
  if (!in_cone(z_t, k.p_t, k.zt_css) || !in_cone(z_r, k.p_r, k.zr_css)) return false;
  if (!(k.coupling > 0.0) || !(k.p_t.norm() >= kMinPenetration) || !(k.p_r.norm() >= kMinPenetration)) return true;
  const double at = z_t.dot(k.p_t.normalized()), ar = z_r.dot(k.p_r.normalized());
  return k.coupling * at <= k.length * ar + tol && k.coupling * k.length * ar <= at + tol;
}

}  // namespace sh
