// Surfaces with samples on a known quad or triangular lattice, and the lattice's true patches:
// the fixtures of the candidate-patch tests (and of the detection tests that build on them).
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/synth/synthetic_pattern.h"

#include <string>
#include <vector>

namespace nrg::test {

/// A mesh, sample vertices on a lattice, and the lattice cells as cycles of sample indices.
struct SampledLattice {
  std::string name;
  Mesh mesh;
  std::vector<int> samples;               ///< mesh vertex of each lattice point
  std::vector<std::vector<int>> patches;  ///< true cells, sample indices in cyclic order
  int sides = 4;                          ///< 3 or 4
  double spacing = 0;                     ///< smallest lattice spacing, about d_s (mesh units)
};

/// Quad lattice of cx × cy cells on a flat grid, k mesh cells per lattice cell, spacing 1.
SampledLattice quadLatticeOnGrid(int cx, int cy, int k = 4);
/// Triangular lattice of rows × cols points (odd rows shifted by half) on a flat grid, spacing 1;
/// every lattice point is a grid vertex.
SampledLattice triLatticeOnGrid(int cols, int rows, int k = 4);
/// Quad lattice of n (around the axis) × m (around the tube) points on a torus (R, r).
SampledLattice quadLatticeOnTorus(int n, int m, int k = 4, double R = 4, double r = 1);
/// Triangular lattice of n × m points (m even; odd rows shifted by half a column) on a torus.
SampledLattice triLatticeOnTorus(int n, int m, int k = 4, double R = 4, double r = 1);
/// The cube's 8 corners on a cube sphere (6 quads).
SampledLattice cubeOnSphere(int n = 8);
/// The vertices of the icosahedron subdivided `level` times (12, 42, 162, …) on an icosphere of
/// `subdivisions` > level: 20 × 4^level triangles, of which the 12 icosahedron vertices have
/// valence 5 and the rest 6. The spacing is the shortest lattice edge (its arc on the unit sphere).
SampledLattice icosahedronOnSphere(int subdivisions = 3, int level = 0);

/// True when `cycle` lists the same cycle as `reference` (up to rotation and reversal).
/// The synthetic study's first sphere quad pattern (`nrg synth --genus 0 --pattern quad --extra 1
/// --seed 1001003`): a cube of 3 × 3 quads a face, 56 points, 8 of valence 3, and 56 extras.
SyntheticPattern studySphereQuads();
bool sameCycle(const std::vector<int>& cycle, const std::vector<int>& reference);

}  // namespace nrg::test
