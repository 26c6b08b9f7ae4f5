#pragma once
// A closed triangle mesh for the deformable brain surface: a subdivided icosahedron
// (vertex neighbours precomputed) and the scan-line voxelisation of its interior.
#include <array>
#include <vector>

#include "mri/grid.hpp"

namespace ll::mri {

struct SurfaceMesh {
  std::vector<Vec3> vertices;                 // grid mm
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<std::vector<int>> neighbours;   // per vertex, the vertices sharing an edge
  std::vector<std::vector<int>> vertexTriangles;
};

// Unit icosphere: 12 vertices at level 0, 10*4^n+2 at level n.
SurfaceMesh icosphere(int subdivisions);
// True when an edge of the mesh passes through one of its triangles (the surface folded
// through itself). Parts of the surface that only come close do not count.
bool selfIntersects(const SurfaceMesh& mesh);
// Mask of voxel centres inside the closed mesh (ray parity along i for each (j,k) row).
MaskGrid voxelise(const SurfaceMesh& mesh, Dims dims, Vec3 spacing);

}  // namespace ll::mri
