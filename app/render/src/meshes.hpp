#pragma once
// Indexed triangle meshes of the scene: built on the CPU, uploaded by the renderer. Internal.
#include "steadyhand/constraints/types.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace sh::render {

/// Interleaved position (mm) and unit normal, as the GPU takes them.
struct MeshVertex {
  float p[3];
  float n[3];
};

struct MeshData {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles, counter-clockwise seen from outside
};

/// A tube of radius r along the polyline (≥ 2 points), `sides` vertices around, with flat end
/// caps. Frames are parallel-transported along the curve so the mesh never twists. Reuses the
/// vectors' storage: vertices are rewritten every call, indices only when the counts change.
/// Returns false (mesh emptied) for fewer than 2 points.
bool build_tube(std::span<const Vec3> centreline, double radius, int sides, MeshData& out);

/// Vertex and index counts of build_tube for n points.
std::size_t tube_vertex_count(std::size_t n_points, int sides);
std::size_t tube_index_count(std::size_t n_points, int sides);

/// A torus in the xy-plane around the origin (axis +z): major radius R (centre of the tube), tube
/// radius r.
MeshData build_torus(double major_radius, double tube_radius, int major_steps, int minor_steps);

/// A unit sphere.
MeshData build_sphere(int slices, int stacks);

/// A closed cylinder of radius 1 from z = 0 to z = 1.
MeshData build_cylinder(int sides);

}  // namespace sh::render
