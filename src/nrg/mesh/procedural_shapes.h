// Procedural surfaces for tests, benchmarks and the built-in demo. All are oriented with
// outward normals (closed shapes) or +z / outward (open ones).
#pragma once

#include "nrg/mesh/mesh.h"

#include <vector>

namespace nrg {

/// Icosahedron subdivided `subdivisions` times (each step splits every triangle into 4) and
/// projected onto the sphere of the given radius. 10·4^s + 2 vertices.
[[nodiscard]] Mesh makeIcosphere(int subdivisions, double radius = 1.0);

/// Latitude–longitude sphere: `rings` ≥ 2 latitude bands, `segments` ≥ 3 longitudes, one vertex
/// at each pole. (rings - 1)·segments + 2 vertices.
[[nodiscard]] Mesh makeUvSphere(int rings, int segments, double radius = 1.0);

/// Cube sphere: the cube [−1,1]³ with each face split into n × n quads (2 triangles each),
/// projected onto the sphere of the given radius. Its 8 cube corners are vertices, so it carries
/// the 6-quad lattice of the cube exactly. 6n² + 2 vertices. Triangles 2k and 2k + 1 are the
/// halves (a, b, c) and (a, c, d) of grid quad (a, b, c, d), counter-clockwise from outside.
[[nodiscard]] Mesh makeCubeSphere(int n, double radius = 1.0);
/// Torus around the z axis: `majorSegments` ≥ 3 around the axis, `minorSegments` ≥ 3 around the
/// tube, major radius R and tube radius r (R > r > 0).
[[nodiscard]] Mesh makeTorus(int majorSegments, int minorSegments, double R = 1.0, double r = 0.35);

/// Open cylinder along z from 0 to `height`, with 2 boundary loops: `segments` ≥ 3 around,
/// `rows` ≥ 1 along.
[[nodiscard]] Mesh makeCylinder(int segments, int rows, double radius = 1.0, double height = 2.0);

/// Flat grid in the z = 0 plane over [0, width] × [0, height], nx × ny quads split into triangles
/// along the (i,j)–(i+1,j+1) diagonal; one boundary loop.
[[nodiscard]] Mesh makeGrid(int nx, int ny, double width = 1.0, double height = 1.0);

/// Closed surface of genus g ≥ 0: a thickened plate with g square holes in a row. `resolution`
/// ≥ 1 is the number of grid cells per unit block (the plate is (2g+1) × 3 blocks, 0.5 thick).
[[nodiscard]] Mesh makeGenusSurface(int genus, int resolution = 4);

/// A surface carrying smooth bumps at the points of a lattice, with the bump vertices.
struct LatticeSurface {
  Mesh mesh;
  std::vector<int> bumpVertices;  ///< the vertex at the top of each bump (the ground truth)
  int rows = 0, columns = 0;      ///< lattice size; bump (i, j) is bumpVertices[i * columns + j]
};

/// Options of makeBumpyTorus().
struct BumpyTorusOptions {
  int bumpsAround = 12;      ///< bumps around the z axis (major direction)
  int bumpsAcross = 6;       ///< bumps around the tube (minor direction)
  int samplesPerBump = 8;    ///< mesh vertices between adjacent bumps, in each direction
  double majorRadius = 1.0;  ///< R, absolute
  double minorRadius = 0.4;  ///< r, absolute
  double bumpHeight = 0.06;  ///< displacement at a bump's top along the normal, absolute
  double bumpWidth = 0.25;   ///< Gaussian σ of a bump, relative to the local lattice spacing
};

/// A torus with a quad lattice of Gaussian bumps (the demo surface with a known near-regular
/// pattern). Bump (i, j) sits at major angle 2π i / bumpsAround and minor angle 2π j / bumpsAcross.
[[nodiscard]] LatticeSurface makeBumpyTorus(const BumpyTorusOptions& options = {});

/// Options of makeBumpyPlane().
struct BumpyPlaneOptions {
  int rows = 5, columns = 5;  ///< bumps along y and along x
  int samplesPerBump = 12;    ///< grid cells between adjacent bumps, in each direction
  double spacing = 1.0;       ///< distance between adjacent bumps (absolute); half of it is margin
  double bumpHeight = 0.25;   ///< height of a bump of scale 1 (absolute)
  double bumpWidth = 0.15;    ///< Gaussian σ of a bump of scale 1, relative to the spacing
  /// Empty, or one factor per bump (row-major): bump k is the scale-1 bump scaled by scales[k]
  /// about its foot point, in height and width alike (a similarity image of it).
  std::vector<double> scales;
};

/// A flat square grid in the z = 0 plane with a rows × columns lattice of Gaussian bumps, each a
/// similar copy of one element; bump (i, j) has its foot at ((j + ½) spacing, (i + ½) spacing).
/// The grid has samplesPerBump cells per spacing, so every bump top is a vertex.
[[nodiscard]] LatticeSurface makeBumpyPlane(const BumpyPlaneOptions& options = {});

}  // namespace nrg
