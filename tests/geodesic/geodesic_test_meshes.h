// Meshes shared by the geodesic test suites.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/mesh/procedural_shapes.h"

#include <cmath>
#include <random>

namespace nrg::test {

/// A grid with jittered interior vertices and a height field: boundary, obtuse and non-flat
/// triangles, and (from the jitter) no two shortest paths of equal length.
inline Mesh bumpyJitteredGrid(int n, double jitter, unsigned seed) {
  const Mesh g = makeGrid(n, n, 1.0, 1.0);
  Positions V = g.V();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter / n, jitter / n);
  for (int v = 0; v < g.numVertices(); ++v) {
    if (!g.isBoundaryVertex(v)) {
      V(v, 0) += u(rng);
      V(v, 1) += u(rng);
    }
    V(v, 2) = 0.15 * std::sin(6 * V(v, 0)) * std::cos(5 * V(v, 1));
  }
  return {V, g.F()};
}

/// A hyperbolic paraboloid: every interior vertex is a saddle (angle sum above 2π).
inline Mesh saddleSurface(int n) {
  const Mesh g = makeGrid(n, n, 2.0, 2.0);
  Positions V = g.V();
  for (int v = 0; v < g.numVertices(); ++v) {
    const double x = V(v, 0) - 1, y = V(v, 1) - 1;
    V(v, 0) = x;
    V(v, 1) = y;
    V(v, 2) = 0.6 * (x * x - y * y);
  }
  return {V, g.F()};
}

}  // namespace nrg::test
