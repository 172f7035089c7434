// Procedural test surfaces: icosphere (Loop-style 1:4 subdivision with projection), UV sphere,
// torus, cylinder, grid, a thickened plate of genus g, and a torus with a bump lattice.
#include "nrg/mesh/procedural_shapes.h"

#include "nrg/core/errors.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

namespace nrg {

namespace {

constexpr double kPi = std::numbers::pi;

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInputError(what);
}

Mesh fromLists(const std::vector<Eigen::Vector3d>& pts, const std::vector<Eigen::Vector3i>& tris) {
  Positions V(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  Faces F(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
  return {std::move(V), std::move(F)};
}

/// Adds the two triangles of quad (a, b, c, d), counter-clockwise, split along a–c.
void addQuad(std::vector<Eigen::Vector3i>& tris, int a, int b, int c, int d) {
  tris.emplace_back(a, b, c);
  tris.emplace_back(a, c, d);
}

}  // namespace

Mesh makeIcosphere(int subdivisions, double radius) {
  require(subdivisions >= 0 && subdivisions <= 9, "icosphere: subdivisions must be in [0, 9]");
  require(radius > 0, "icosphere: radius must be positive");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> pts = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : pts) p.normalize();
  std::vector<Eigen::Vector3i> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      pts.push_back((pts[a] + pts[b]).normalized());
      const int id = static_cast<int>(pts.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(tris.size() * 4);
    for (const auto& f : tris) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.emplace_back(f[0], ab, ca);
      next.emplace_back(f[1], bc, ab);
      next.emplace_back(f[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    tris = std::move(next);
  }
  for (auto& p : pts) p *= radius;
  return fromLists(pts, tris);
}

Mesh makeUvSphere(int rings, int segments, double radius) {
  require(rings >= 2 && segments >= 3, "UV sphere: needs rings >= 2 and segments >= 3");
  require(radius > 0, "UV sphere: radius must be positive");
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  pts.emplace_back(0, 0, radius);
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      pts.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                       radius * std::cos(theta));
    }
  }
  pts.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(pts.size()) - 1;
  auto id = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) tris.emplace_back(0, id(1, j), id(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) addQuad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  for (int j = 0; j < segments; ++j) tris.emplace_back(south, id(rings - 1, j + 1), id(rings - 1, j));
  return fromLists(pts, tris);
}

Mesh makeCubeSphere(int n, double radius) {
  require(n >= 1 && n <= 512, "cube sphere: n must be in [1, 512]");
  require(radius > 0, "cube sphere: radius must be positive");
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  std::map<std::array<int, 3>, int> ids;  // by integer lattice point in [0, 2n]³ on the cube
  auto id = [&](const Eigen::Vector3i& q) {
    const std::array<int, 3> key{q.x(), q.y(), q.z()};
    const auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    pts.push_back((q.cast<double>() / n - Eigen::Vector3d::Ones()).normalized() * radius);
    ids.emplace(key, static_cast<int>(pts.size()) - 1);
    return static_cast<int>(pts.size()) - 1;
  };
  for (int d = 0; d < 3; ++d) {
    for (const int side : {0, 1}) {
      // Face axis d at 0 or 2n; (u, w) span it with u × w pointing outward.
      Eigen::Vector3i u = Eigen::Vector3i::Unit((d + 1) % 3), w = Eigen::Vector3i::Unit((d + 2) % 3);
      if (side == 0) std::swap(u, w);
      const Eigen::Vector3i origin = Eigen::Vector3i::Unit(d) * (2 * n * side);
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          auto at = [&](int i, int j) { return id(origin + 2 * i * u + 2 * j * w); };
          addQuad(tris, at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1));
        }
      }
    }
  }
  return fromLists(pts, tris);
}

Mesh makeTorus(int majorSegments, int minorSegments, double R, double r) {
  require(majorSegments >= 3 && minorSegments >= 3, "torus: needs at least 3 segments in each direction");
  require(R > r && r > 0, "torus: needs R > r > 0");
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  for (int i = 0; i < majorSegments; ++i) {
    const double u = 2 * kPi * i / majorSegments;
    for (int j = 0; j < minorSegments; ++j) {
      const double v = 2 * kPi * j / minorSegments;
      pts.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return (i % majorSegments) * minorSegments + (j % minorSegments); };
  for (int i = 0; i < majorSegments; ++i) {
    for (int j = 0; j < minorSegments; ++j) addQuad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  return fromLists(pts, tris);
}

Mesh makeCylinder(int segments, int rows, double radius, double height) {
  require(segments >= 3 && rows >= 1, "cylinder: needs segments >= 3 and rows >= 1");
  require(radius > 0 && height > 0, "cylinder: radius and height must be positive");
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * kPi * i / segments;
      pts.emplace_back(radius * std::cos(a), radius * std::sin(a), height * j / rows);
    }
  }
  auto id = [&](int i, int j) { return j * segments + (i % segments); };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < segments; ++i) addQuad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  return fromLists(pts, tris);
}

Mesh makeGrid(int nx, int ny, double width, double height) {
  require(nx >= 1 && ny >= 1, "grid: needs nx >= 1 and ny >= 1");
  require(width > 0 && height > 0, "grid: width and height must be positive");
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) pts.emplace_back(width * i / nx, height * j / ny, 0.0);
  }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) addQuad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  return fromLists(pts, tris);
}

Mesh makeGenusSurface(int genus, int resolution) {
  require(genus >= 0 && genus <= 64, "genus surface: genus must be in [0, 64]");
  require(resolution >= 1 && resolution <= 64, "genus surface: resolution must be in [1, 64]");
  const int b = resolution;
  const int W = (2 * genus + 1) * b, H = 3 * b;
  const double cell = 1.0 / b, thickness = 0.5;
  const int layers = std::max(1, static_cast<int>(std::lround(thickness / cell)));
  auto hole = [&](int cx, int cy) {
    const int bx = cx / b, by = cy / b;
    return bx % 2 == 1 && by == 1;
  };
  auto solid = [&](int cx, int cy) { return cx >= 0 && cy >= 0 && cx < W && cy < H && !hole(cx, cy); };

  // Grid points that some solid cell touches, on the top (layer 0) and bottom (layer `layers`).
  std::vector<int> top((W + 1) * (H + 1), -1), bottom((W + 1) * (H + 1), -1);
  std::vector<Eigen::Vector3d> pts;
  auto gp = [&](int x, int y) { return y * (W + 1) + x; };
  for (int y = 0; y <= H; ++y) {
    for (int x = 0; x <= W; ++x) {
      if (solid(x, y) || solid(x - 1, y) || solid(x, y - 1) || solid(x - 1, y - 1)) {
        top[gp(x, y)] = static_cast<int>(pts.size());
        pts.emplace_back(x * cell, y * cell, thickness / 2);
      }
    }
  }
  for (int y = 0; y <= H; ++y) {
    for (int x = 0; x <= W; ++x) {
      if (top[gp(x, y)] >= 0) {
        bottom[gp(x, y)] = static_cast<int>(pts.size());
        pts.emplace_back(x * cell, y * cell, -thickness / 2);
      }
    }
  }
  std::vector<Eigen::Vector3i> tris;
  struct Directed {
    int a, b;  // grid points of a top boundary halfedge a → b
  };
  std::map<std::pair<int, int>, int> topEdges;  // directed top halfedge → count
  for (int cy = 0; cy < H; ++cy) {
    for (int cx = 0; cx < W; ++cx) {
      if (!solid(cx, cy)) continue;
      const int p00 = gp(cx, cy), p10 = gp(cx + 1, cy), p11 = gp(cx + 1, cy + 1), p01 = gp(cx, cy + 1);
      addQuad(tris, top[p00], top[p10], top[p11], top[p01]);
      addQuad(tris, bottom[p00], bottom[p01], bottom[p11], bottom[p10]);
      const int ring[4] = {p00, p10, p11, p01};
      for (int k = 0; k < 4; ++k) ++topEdges[{ring[k], ring[(k + 1) % 4]}];
    }
  }
  // Columns of wall vertices between the top and bottom of each boundary grid point.
  std::map<int, std::vector<int>> column;
  auto wallColumn = [&](int g) -> const std::vector<int>& {
    auto it = column.find(g);
    if (it != column.end()) return it->second;
    std::vector<int> c{top[g]};
    const Eigen::Vector3d p = pts[top[g]];
    for (int l = 1; l < layers; ++l) {
      c.push_back(static_cast<int>(pts.size()));
      pts.emplace_back(p.x(), p.y(), thickness / 2 - thickness * l / layers);
    }
    c.push_back(bottom[g]);
    return column.emplace(g, std::move(c)).first->second;
  };
  std::vector<Directed> boundary;
  for (const auto& [e, count] : topEdges) {
    if (topEdges.find({e.second, e.first}) == topEdges.end()) boundary.push_back({e.first, e.second});
  }
  for (const auto& d : boundary) {
    const std::vector<int> ca = wallColumn(d.a);
    const std::vector<int>& cb = wallColumn(d.b);
    for (int l = 0; l < layers; ++l) addQuad(tris, cb[l], ca[l], ca[l + 1], cb[l + 1]);
  }
  return fromLists(pts, tris);
}

LatticeSurface makeBumpyPlane(const BumpyPlaneOptions& o) {
  require(o.rows >= 1 && o.columns >= 1, "bumpy plane: needs at least one row and one column of bumps");
  require(o.samplesPerBump >= 2 && o.samplesPerBump % 2 == 0, "bumpy plane: samplesPerBump must be even and >= 2");
  require(o.spacing > 0 && o.bumpWidth > 0, "bumpy plane: spacing and bumpWidth must be positive");
  const std::size_t count = static_cast<std::size_t>(o.rows) * static_cast<std::size_t>(o.columns);
  require(o.scales.empty() || o.scales.size() == count, "bumpy plane: give one scale per bump, or none");
  for (const double s : o.scales) require(s > 0, "bumpy plane: scales must be positive");
  const int nx = o.columns * o.samplesPerBump, ny = o.rows * o.samplesPerBump;
  const double h = o.spacing / o.samplesPerBump, sigma = o.bumpWidth * o.spacing;
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = i * h, y = j * h;
      double z = 0;
      for (int r = 0; r < o.rows; ++r) {
        for (int c = 0; c < o.columns; ++c) {
          const double s = o.scales.empty() ? 1.0 : o.scales[static_cast<std::size_t>(r * o.columns + c)];
          const double dx = x - (c + 0.5) * o.spacing, dy = y - (r + 0.5) * o.spacing;
          z += s * o.bumpHeight * std::exp(-0.5 * (dx * dx + dy * dy) / (s * s * sigma * sigma));
        }
      }
      pts.emplace_back(x, y, z);
    }
  }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) addQuad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  LatticeSurface s{fromLists(pts, tris), {}, o.rows, o.columns};
  const int half = o.samplesPerBump / 2;
  for (int r = 0; r < o.rows; ++r) {
    for (int c = 0; c < o.columns; ++c)
      s.bumpVertices.push_back(id(c * o.samplesPerBump + half, r * o.samplesPerBump + half));
  }
  return s;
}

LatticeSurface makeBumpyTorus(const BumpyTorusOptions& o) {
  require(o.bumpsAround >= 3 && o.bumpsAcross >= 3, "bumpy torus: needs at least 3 bumps in each direction");
  require(o.samplesPerBump >= 2, "bumpy torus: needs samplesPerBump >= 2");
  require(o.majorRadius > o.minorRadius && o.minorRadius > 0, "bumpy torus: needs R > r > 0");
  require(o.bumpWidth > 0, "bumpy torus: bumpWidth must be positive");
  const int nu = o.bumpsAround * o.samplesPerBump, nv = o.bumpsAcross * o.samplesPerBump;
  const double R = o.majorRadius, r = o.minorRadius;
  const double du = 2 * kPi / o.bumpsAround, dv = 2 * kPi / o.bumpsAcross;  // lattice spacing in angles
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> tris;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * kPi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double v = 2 * kPi * j / nv;
      const Eigen::Vector3d n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      const Eigen::Vector3d p((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                              r * std::sin(v));
      // Offsets to the nearest lattice point, measured in units of the lattice spacing.
      const double su = u / du - std::round(u / du);
      const double sv = v / dv - std::round(v / dv);
      double h = 0;  // the neighbouring bumps' tails keep the surface smooth across cells
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const double s2 = ((su - di) * (su - di) + (sv - dj) * (sv - dj)) / (o.bumpWidth * o.bumpWidth);
          h += std::exp(-0.5 * s2);
        }
      }
      pts.push_back(p + o.bumpHeight * h * n);
    }
  }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) addQuad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  LatticeSurface s{fromLists(pts, tris), {}, o.bumpsAround, o.bumpsAcross};
  for (int i = 0; i < o.bumpsAround; ++i) {
    for (int j = 0; j < o.bumpsAcross; ++j) s.bumpVertices.push_back(id(i * o.samplesPerBump, j * o.samplesPerBump));
  }
  return s;
}

}  // namespace nrg
