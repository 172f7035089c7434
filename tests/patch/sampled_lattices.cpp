#include "sampled_lattices.h"

#include "nrg/mesh/procedural_shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nrg::test {

namespace {

// The two triangles of each cell (i, j) of a triangular lattice whose odd rows are shifted by
// half a column: i < cells across, j < cells up; `sample(i, j)` wraps or not as the surface does.
template <class SampleFn>
void addTriangleCells(std::vector<std::vector<int>>& patches, int across, int up, SampleFn&& sample) {
  for (int j = 0; j < up; ++j) {
    for (int i = 0; i < across; ++i) {
      if (j % 2 == 0) {
        patches.push_back({sample(i, j), sample(i + 1, j), sample(i, j + 1)});
        patches.push_back({sample(i, j + 1), sample(i + 1, j), sample(i + 1, j + 1)});
      } else {
        patches.push_back({sample(i, j), sample(i + 1, j), sample(i + 1, j + 1)});
        patches.push_back({sample(i, j), sample(i + 1, j + 1), sample(i, j + 1)});
      }
    }
  }
}

}  // namespace

SampledLattice quadLatticeOnGrid(int cx, int cy, int k) {
  SampledLattice L{"quad lattice on a grid", makeGrid(cx * k, cy * k, cx, cy), {}, {}, 4, 1.0};
  const int rowLength = cx * k + 1;
  auto sample = [&](int i, int j) { return j * (cx + 1) + i; };
  for (int j = 0; j <= cy; ++j) {
    for (int i = 0; i <= cx; ++i) L.samples.push_back(j * k * rowLength + i * k);
  }
  for (int j = 0; j < cy; ++j) {
    for (int i = 0; i < cx; ++i)
      L.patches.push_back({sample(i, j), sample(i + 1, j), sample(i + 1, j + 1), sample(i, j + 1)});
  }
  return L;
}

SampledLattice triLatticeOnGrid(int cols, int rows, int k) {
  // Grid spacing: s / (2k) across, (√3/2) s / k up, so lattice points fall on vertices. The first
  // and last rows lie on the boundary; a margin of one lattice spacing on the left and right keeps
  // the zig-zag ends off it (two boundary samples are joined along the boundary, Sec. 3.1(a)(ii),
  // which near a grid corner would replace a lattice edge).
  const int margin = 2 * k;
  const int nx = (2 * cols - 1) * k + 2 * margin, ny = (rows - 1) * k;
  const double width = cols - 0.5 + 2, height = (rows - 1) * std::sqrt(3.0) / 2;
  SampledLattice L{"triangular lattice on a grid", makeGrid(nx, ny, width, height), {}, {}, 3, 1.0};
  auto sample = [&](int i, int j) { return j * cols + i; };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) L.samples.push_back(j * k * (nx + 1) + margin + (2 * i + j % 2) * k);
  }
  addTriangleCells(L.patches, cols - 1, rows - 1, sample);
  return L;
}

SampledLattice quadLatticeOnTorus(int n, int m, int k, double R, double r) {
  SampledLattice L{"quad lattice on a torus",
                   makeTorus(n * k, m * k, R, r),
                   {},
                   {},
                   4,
                   2 * std::numbers::pi * std::min((R - r) / n, r / m)};
  auto sample = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) L.samples.push_back(i * k * (m * k) + j * k);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j)
      L.patches.push_back({sample(i, j), sample(i + 1, j), sample(i + 1, j + 1), sample(i, j + 1)});
  }
  return L;
}

SampledLattice triLatticeOnTorus(int n, int m, int k, double R, double r) {
  // Mesh: 2nk segments around the axis (half-column offsets are vertices), mk around the tube.
  const int major = 2 * n * k, minor = m * k;
  SampledLattice L{"triangular lattice on a torus",
                   makeTorus(major, minor, R, r),
                   {},
                   {},
                   3,
                   2 * std::numbers::pi * std::min((R - r) / n, r / m)};
  auto sample = [&](int i, int j) { return ((j + m) % m) * n + (i + n) % n; };
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) L.samples.push_back(((2 * i + j % 2) * k % major) * minor + j * k);
  }
  addTriangleCells(L.patches, n, m, sample);
  return L;
}

namespace {

int nearestVertex(const Mesh& mesh, const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 1; v < mesh.numVertices(); ++v) {
    if ((mesh.position(v) - p).squaredNorm() < (mesh.position(best) - p).squaredNorm()) best = v;
  }
  return best;
}

}  // namespace

SampledLattice cubeOnSphere(int n) {
  SampledLattice L{"cube on a sphere", makeCubeSphere(n), {}, {}, 4, std::acos(1.0 / 3.0)};
  for (int c = 0; c < 8; ++c) {  // corner c = (x, y, z) bits
    const Eigen::Vector3d p((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
    L.samples.push_back(nearestVertex(L.mesh, p.normalized()));
  }
  L.patches = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  return L;
}

SampledLattice icosahedronOnSphere(int subdivisions, int level) {
  SampledLattice L{"icosahedron on a sphere", makeIcosphere(subdivisions), {}, {}, 3, 0};
  const Mesh ico = makeIcosphere(level);
  for (int v = 0; v < ico.numVertices(); ++v) L.samples.push_back(nearestVertex(L.mesh, ico.position(v)));
  L.spacing = std::numbers::pi;
  for (int f = 0; f < ico.numFaces(); ++f) {
    L.patches.push_back({ico.F()(f, 0), ico.F()(f, 1), ico.F()(f, 2)});
    for (int k = 0; k < 3; ++k) {
      const double cosine = ico.position(ico.F()(f, k)).dot(ico.position(ico.F()(f, (k + 1) % 3)));
      L.spacing = std::min(L.spacing, std::acos(std::clamp(cosine, -1.0, 1.0)));
    }
  }
  return L;
}

SyntheticPattern studySphereQuads() {
  SyntheticPatternOptions so;
  so.genus = 0;
  so.lattice = SyntheticLattice::Quad;
  so.extra = 1;
  so.seed = 1001003;
  return makeSyntheticPattern(so);
}

bool sameCycle(const std::vector<int>& cycle, const std::vector<int>& reference) {
  const std::size_t n = reference.size();
  if (cycle.size() != n) return false;
  for (std::size_t shift = 0; shift < n; ++shift) {
    bool forward = true, backward = true;
    for (std::size_t i = 0; i < n; ++i) {
      forward = forward && cycle[(i + shift) % n] == reference[i];
      backward = backward && cycle[(shift + n - i) % n] == reference[i];
    }
    if (forward || backward) return true;
  }
  return false;
}

}  // namespace nrg::test
