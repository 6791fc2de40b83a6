#include "meshes.hpp"

#include <cmath>
#include <numbers>

namespace sh::render {

namespace {
MeshVertex vtx(const Vec3& p, const Vec3& n) {
  return {{float(p.x()), float(p.y()), float(p.z())}, {float(n.x()), float(n.y()), float(n.z())}};
}
Vec3 any_perpendicular(const Vec3& t) {
  const Vec3 a = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (a - t * t.dot(a)).normalized();
}
}  // namespace

std::size_t tube_vertex_count(std::size_t n, int sides) { return n * sides + 2 * (sides + 1); }
std::size_t tube_index_count(std::size_t n, int sides) { return (n - 1) * sides * 6 + 2 * sides * 3; }

bool build_tube(std::span<const Vec3> c, double radius, int sides, MeshData& out) {
  const std::size_t n = c.size();
  if (n < 2 || sides < 3) {
    out.vertices.clear();
    out.indices.clear();
    return false;
  }
  const std::size_t nv = tube_vertex_count(n, sides);
  out.vertices.resize(nv);
  std::vector<double> cs(sides), sn(sides);
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    cs[k] = std::cos(a);
    sn[k] = std::sin(a);
  }
  auto tangent = [&](std::size_t i) {
    const Vec3 d = c[std::min(i + 1, n - 1)] - c[i == 0 ? 0 : i - 1];
    const double len = d.norm();
    return len > 1e-12 ? Vec3(d / len) : Vec3(Vec3::UnitX());
  };
  // Parallel transport: each frame's normal is the previous one with its tangential part removed.
  Vec3 t = tangent(0);
  Vec3 nrm = any_perpendicular(t);
  Vec3 t0 = t, n0 = nrm, b0 = t.cross(nrm);
  Vec3 tl = t, nl = nrm, bl = b0;
  for (std::size_t i = 0; i < n; ++i) {
    t = tangent(i);
    Vec3 m = nrm - t * t.dot(nrm);
    if (m.squaredNorm() < 1e-12) m = any_perpendicular(t);
    nrm = m.normalized();
    const Vec3 b = t.cross(nrm);
    for (int k = 0; k < sides; ++k) {
      const Vec3 dir = nrm * cs[k] + b * sn[k];
      out.vertices[i * sides + k] = vtx(c[i] + radius * dir, dir);
    }
    if (i == 0) {
      t0 = t;
      n0 = nrm;
      b0 = b;
    }
    tl = t;
    nl = nrm;
    bl = b;
  }
  // End caps: a centre vertex and a ring with the axial normal.
  const std::size_t cap0 = n * sides, cap1 = cap0 + sides + 1;
  out.vertices[cap0] = vtx(c[0], -t0);
  out.vertices[cap1] = vtx(c[n - 1], tl);
  for (int k = 0; k < sides; ++k) {
    out.vertices[cap0 + 1 + k] = vtx(c[0] + radius * (n0 * cs[k] + b0 * sn[k]), -t0);
    out.vertices[cap1 + 1 + k] = vtx(c[n - 1] + radius * (nl * cs[k] + bl * sn[k]), tl);
  }
  const std::size_t ni = tube_index_count(n, sides);
  if (out.indices.size() != ni) {
    out.indices.clear();
    out.indices.reserve(ni);
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (int k = 0; k < sides; ++k) {
        const auto a = std::uint32_t(i * sides + k), b = std::uint32_t(i * sides + (k + 1) % sides);
        const auto a2 = a + std::uint32_t(sides), b2 = b + std::uint32_t(sides);
        out.indices.insert(out.indices.end(), {a, b, b2, a, b2, a2});
      }
    for (int k = 0; k < sides; ++k) {
      const auto k1 = std::uint32_t(1 + k), k2 = std::uint32_t(1 + (k + 1) % sides);
      out.indices.insert(out.indices.end(), {std::uint32_t(cap0), std::uint32_t(cap0) + k2, std::uint32_t(cap0) + k1});
      out.indices.insert(out.indices.end(), {std::uint32_t(cap1), std::uint32_t(cap1) + k1, std::uint32_t(cap1) + k2});
    }
  }
  return true;
}

MeshData build_torus(double R, double r, int nu, int nv) {
  MeshData m;
  for (int i = 0; i < nu; ++i) {
    const double u = 2.0 * std::numbers::pi * i / nu;
    const Vec3 radial(std::cos(u), std::sin(u), 0.0);
    for (int j = 0; j < nv; ++j) {
      const double v = 2.0 * std::numbers::pi * j / nv;
      const Vec3 n = radial * std::cos(v) + Vec3::UnitZ() * std::sin(v);
      m.vertices.push_back(vtx(radial * R + n * r, n));
    }
  }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const auto a = std::uint32_t(i * nv + j), b = std::uint32_t(((i + 1) % nu) * nv + j);
      const auto c = std::uint32_t(((i + 1) % nu) * nv + (j + 1) % nv), d = std::uint32_t(i * nv + (j + 1) % nv);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  return m;
}

MeshData build_sphere(int slices, int stacks) {
  MeshData m;
  for (int i = 0; i <= stacks; ++i) {
    const double th = std::numbers::pi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / slices;
      const Vec3 n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      m.vertices.push_back(vtx(n, n));
    }
  }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const auto a = std::uint32_t(i * (slices + 1) + j), b = a + std::uint32_t(slices + 1);
      m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  return m;
}

MeshData build_cylinder(int sides) {
  MeshData m;
  for (int z = 0; z <= 1; ++z)
    for (int k = 0; k < sides; ++k) {
      const double a = 2.0 * std::numbers::pi * k / sides;
      const Vec3 n(std::cos(a), std::sin(a), 0.0);
      m.vertices.push_back(vtx(n + Vec3(0, 0, z), n));
    }
  for (int k = 0; k < sides; ++k) {
    const auto a = std::uint32_t(k), b = std::uint32_t((k + 1) % sides);
    m.indices.insert(m.indices.end(),
                     {a, b, b + std::uint32_t(sides), a, b + std::uint32_t(sides), a + std::uint32_t(sides)});
  }
  return m;
}

}  // namespace sh::render
