// Synthetic near-regular patterns for the robustness study of Huang, Guibas & Mitra 2014, Sec. 5
// (Fig. 13–14): a coarse lattice mesh of genus 0–3 refined and smoothed into a surface, Gaussian
// bumps as the texture elements at its vertices, and the paper's modifications (i)–(v).
// Smoothing of the plates: Taubin, "A signal processing approach to fair surface design" (1995).
#include "nrg/synth/synthetic_pattern.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/procedural_shapes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <set>

namespace nrg {

namespace {

constexpr double kPi = std::numbers::pi;

enum class Shape { Sphere, Torus, Plate };

// A thin tube: a lattice regular in the conformal coordinates has its scale vary as R + r cos v,
// over the four rows below from 0.80 to 1.14, so that its elements stay about evenly spaced, as
// in a near-regular pattern (with r = 0.45 the scale would vary 2.6 times).
constexpr double kTorusR = 1.0, kTorusr = 0.25;

// A coarse polygon mesh: its vertices are the lattice points, its faces the lattice patches.
struct Lattice {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::vector<int>> F;  // 3 or 4 corners, counter-clockwise seen from outside
  Shape shape = Shape::Sphere;
};

Lattice sphereQuads() {  // the cube [−1, 1]³ with 3 × 3 quads per face, on the unit sphere
  const Mesh cube = makeCubeSphere(3);
  Lattice L;
  L.shape = Shape::Sphere;
  for (int v = 0; v < cube.numVertices(); ++v) L.V.push_back(cube.position(v));
  for (int f = 0; f + 1 < cube.numFaces(); f += 2) {  // triangles 2k, 2k + 1 are quad k: (a, b, c), (a, c, d)
    L.F.push_back({cube.F()(f, 0), cube.F()(f, 1), cube.F()(f, 2), cube.F()(f + 1, 2)});
  }
  return L;
}

Lattice sphereTriangles() {  // the icosahedron split once: 42 points, valence 5 and 6
  const Mesh ico = makeIcosphere(1);
  Lattice L;
  L.shape = Shape::Sphere;
  for (int v = 0; v < ico.numVertices(); ++v) L.V.push_back(ico.position(v).normalized());
  for (int f = 0; f < ico.numFaces(); ++f) L.F.push_back({ico.F()(f, 0), ico.F()(f, 1), ico.F()(f, 2)});
  return L;
}

Eigen::Vector3d torusPoint(double u, double v) {
  return {(kTorusR + kTorusr * std::cos(v)) * std::cos(u), (kTorusR + kTorusr * std::cos(v)) * std::sin(u),
          kTorusr * std::sin(v)};
}

// The tube angle v at the fraction x ∈ [0, 1) of the torus's isothermal period in w, where
// dw = r dv / (R + r cos v): (u, w) is conformal, so a lattice that is regular in (u, w) keeps
// its angles on the surface (its scale varies as R + r cos v). Integrating gives
// tan(v/2) = sqrt((R + r)/(R − r)) tan(π x).
double torusTubeAngle(double x) {
  const double v =
      2 * std::atan2(std::sqrt((kTorusR + kTorusr) / (kTorusR - kTorusr)) * std::sin(kPi * x), std::cos(kPi * x));
  return v < 0 ? v + 2 * kPi : v;
}

// A lattice regular in the torus's isothermal coordinates (u, w), so that the lattice keeps its
// angles on the surface. The period of w is W = 2π r / sqrt(R² − r²) = 1.62: 16 × 4 squares (row
// height W/4 = 0.405 against the step 2π/16 = 0.393), or 13 × 4 staggered near-equilateral
// triangles (row height 0.838 × the step 2π/13, against √3/2 = 0.866). The rows sit half a row
// off the inner equator, where a row's neighbours would be joined by two shortest geodesics of
// equal length (one each side of the hole), which are ties.
Lattice torusLattice(bool triangles) {
  const int a = triangles ? 13 : 16, b = 4;
  Lattice L;
  L.shape = Shape::Torus;
  for (int i = 0; i < a; ++i) {
    for (int j = 0; j < b; ++j) {
      const double shift = triangles && j % 2 == 1 ? 0.5 : 0.0;
      L.V.push_back(torusPoint(2 * kPi * (i + shift) / a, torusTubeAngle((j + 0.5) / b)));
    }
  }
  auto id = [&](int i, int j) { return ((i % a + a) % a) * b + (j % b); };
  for (int i = 0; i < a; ++i) {
    for (int j = 0; j < b; ++j) {
      if (!triangles) {
        L.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else if (j % 2 == 0) {  // row j unshifted, row j + 1 shifted right by ½
        L.F.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        L.F.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {  // row j shifted, row j + 1 unshifted
        L.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        L.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  return L;
}

// A plate of (2g + 1) × 3 unit blocks, one block thick, with g square holes; quads are the unit
// faces of the blocks (split into two triangles each for a tri lattice).
Lattice plateLattice(int genus, bool triangles) {
  const int W = 2 * genus + 1, H = 3;
  auto solid = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && !(x % 2 == 1 && y == 1); };
  Lattice L;
  L.shape = Shape::Plate;
  std::vector<int> top((W + 1) * (H + 1), -1), bottom((W + 1) * (H + 1), -1);
  auto gp = [&](int x, int y) { return y * (W + 1) + x; };
  for (int layer = 0; layer < 2; ++layer) {
    for (int y = 0; y <= H; ++y) {
      for (int x = 0; x <= W; ++x) {
        if (solid(x, y) || solid(x - 1, y) || solid(x, y - 1) || solid(x - 1, y - 1)) {
          (layer == 0 ? top : bottom)[static_cast<std::size_t>(gp(x, y))] = static_cast<int>(L.V.size());
          L.V.emplace_back(x, y, layer == 0 ? 0.5 : -0.5);
        }
      }
    }
  }
  std::vector<std::vector<int>> quads;
  std::set<std::pair<int, int>> topEdges;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!solid(x, y)) continue;
      const int ring[4] = {gp(x, y), gp(x + 1, y), gp(x + 1, y + 1), gp(x, y + 1)};
      quads.push_back({top[static_cast<std::size_t>(ring[0])], top[static_cast<std::size_t>(ring[1])],
                       top[static_cast<std::size_t>(ring[2])], top[static_cast<std::size_t>(ring[3])]});
      quads.push_back({bottom[static_cast<std::size_t>(ring[0])], bottom[static_cast<std::size_t>(ring[3])],
                       bottom[static_cast<std::size_t>(ring[2])], bottom[static_cast<std::size_t>(ring[1])]});
      for (int k = 0; k < 4; ++k) topEdges.insert({ring[k], ring[(k + 1) % 4]});
    }
  }
  for (const auto& [a, b] : topEdges) {
    if (topEdges.count({b, a})) continue;  // interior edge
    const auto sa = static_cast<std::size_t>(a), sb = static_cast<std::size_t>(b);
    quads.push_back({top[sb], top[sa], bottom[sa], bottom[sb]});
  }
  for (const auto& q : quads) {
    if (triangles) {
      L.F.push_back({q[0], q[1], q[2]});
      L.F.push_back({q[0], q[2], q[3]});
    } else {
      L.F.push_back(q);
    }
  }
  return L;
}

// Refines every lattice face into m × m cells (triangles into m² triangles) with shared edge
// points. Lattice vertex k stays vertex k. Positions are interpolated linearly.
Mesh refine(const Lattice& L, int m) {
  std::vector<Eigen::Vector3d> P = L.V;
  std::vector<Eigen::Vector3i> T;
  std::map<std::pair<int, int>, int> edgeStart;  // (a < b) → id of the point 1/m from a
  auto edgePoint = [&](int a, int b, int k) {    // the point k/m of the way from a to b
    if (k == 0) return a;
    if (k == m) return b;
    const bool forward = a < b;
    const std::pair<int, int> key = forward ? std::make_pair(a, b) : std::make_pair(b, a);
    auto it = edgeStart.find(key);
    if (it == edgeStart.end()) {
      const int first = static_cast<int>(P.size());
      for (int s = 1; s < m; ++s)
        P.push_back(P[static_cast<std::size_t>(key.first)] +
                    (P[static_cast<std::size_t>(key.second)] - P[static_cast<std::size_t>(key.first)]) * s / m);
      it = edgeStart.emplace(key, first).first;
    }
    return it->second + (forward ? k : m - k) - 1;
  };
  for (const auto& f : L.F) {
    if (f.size() == 4) {
      std::vector<int> g(static_cast<std::size_t>((m + 1) * (m + 1)));
      auto at = [&](int i, int j) -> int& { return g[static_cast<std::size_t>(j * (m + 1) + i)]; };
      const Eigen::Vector3d c0 = P[static_cast<std::size_t>(f[0])], c1 = P[static_cast<std::size_t>(f[1])],
                            c2 = P[static_cast<std::size_t>(f[2])], c3 = P[static_cast<std::size_t>(f[3])];
      for (int j = 0; j <= m; ++j) {
        for (int i = 0; i <= m; ++i) {
          if (j == 0) {
            at(i, j) = edgePoint(f[0], f[1], i);
          } else if (j == m) {
            at(i, j) = edgePoint(f[3], f[2], i);
          } else if (i == 0) {
            at(i, j) = edgePoint(f[0], f[3], j);
          } else if (i == m) {
            at(i, j) = edgePoint(f[1], f[2], j);
          } else {
            const double u = static_cast<double>(i) / m, v = static_cast<double>(j) / m;
            at(i, j) = static_cast<int>(P.size());
            P.push_back((1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2 + (1 - u) * v * c3);
          }
        }
      }
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < m; ++i) {
          T.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
          T.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
      }
    } else {
      // Barycentric grid (i, j), i + j ≤ m: c0 + i/m (c1 − c0) + j/m (c2 − c0).
      std::map<std::pair<int, int>, int> g;
      const Eigen::Vector3d c0 = P[static_cast<std::size_t>(f[0])], c1 = P[static_cast<std::size_t>(f[1])],
                            c2 = P[static_cast<std::size_t>(f[2])];
      for (int j = 0; j <= m; ++j) {
        for (int i = 0; i + j <= m; ++i) {
          int id = 0;
          if (j == 0) {
            id = edgePoint(f[0], f[1], i);
          } else if (i == 0) {
            id = edgePoint(f[0], f[2], j);
          } else if (i + j == m) {
            id = edgePoint(f[1], f[2], j);
          } else {
            id = static_cast<int>(P.size());
            P.push_back(c0 + (c1 - c0) * i / m + (c2 - c0) * j / m);
          }
          g[{i, j}] = id;
        }
      }
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i + j < m; ++i) {
          T.emplace_back(g[{i, j}], g[{i + 1, j}], g[{i, j + 1}]);
          if (i + j + 1 < m) T.emplace_back(g[{i + 1, j}], g[{i + 1, j + 1}], g[{i, j + 1}]);
        }
      }
    }
  }
  Positions V(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  Faces F(static_cast<Eigen::Index>(T.size()), 3);
  for (std::size_t i = 0; i < T.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = T[i].transpose();
  return {std::move(V), std::move(F)};
}

// Moves the refined points onto the smooth surface: the unit sphere, the torus, or (a plate) by
// Taubin λ|μ smoothing with uniform weights, which rounds the blocks' edges without shrinking.
Positions smooth(const Mesh& mesh, Shape shape, int m) {
  Positions V = mesh.V();
  if (shape == Shape::Sphere) {
    V.rowwise().normalize();
  } else if (shape == Shape::Torus) {
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      const Eigen::Vector3d p = V.row(v).transpose();
      const double u = std::atan2(p.y(), p.x());
      const Eigen::Vector3d c(kTorusR * std::cos(u), kTorusR * std::sin(u), 0);
      V.row(v) = (c + kTorusr * (p - c).normalized()).transpose();
    }
  } else {
    std::vector<std::set<int>> nbr(static_cast<std::size_t>(V.rows()));
    for (Eigen::Index f = 0; f < mesh.F().rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.F()(f, k), b = mesh.F()(f, (k + 1) % 3);
        nbr[static_cast<std::size_t>(a)].insert(b);
        nbr[static_cast<std::size_t>(b)].insert(a);
      }
    }
    const int iterations = 3 * m * m / 4;  // a rounding radius of about half a block
    for (int it = 0; it < iterations; ++it) {
      for (const double factor : {0.6307, -0.6732}) {
        Positions D = Positions::Zero(V.rows(), 3);
        for (Eigen::Index v = 0; v < V.rows(); ++v) {
          const auto& nb = nbr[static_cast<std::size_t>(v)];
          for (const int w : nb) D.row(v) += V.row(w);
          D.row(v) = D.row(v) / static_cast<double>(nb.size()) - V.row(v);
        }
        V += factor * D;
      }
    }
  }
  return V;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInputError("synthetic pattern: " + what);
}

}  // namespace

std::string latticeName(SyntheticLattice lattice) {
  return lattice == SyntheticLattice::Tri ? "tri" : "quad";
}

SyntheticPattern makeSyntheticPattern(const SyntheticPatternOptions& o) {
  require(o.genus >= 0 && o.genus <= 3, "the genus must be 0, 1, 2 or 3");
  require(o.extra >= 0 && o.extra <= 4, "extra elements must be a fraction in [0, 4]");
  require(o.delta >= 0 && o.delta <= 1, "delta must be in [0, 1] (a fraction of the spacing)");
  require(o.minScale > 0 && o.minScale <= 1, "the minimum scale must be in (0, 1]");
  require(o.noise >= 0 && o.noise <= 0.1, "noise must be in [0, 0.1] (a fraction of the bounding-box diagonal)");
  require(o.crop >= 0 && o.crop < 1, "crop must be in [0, 1)");
  require(o.refinement >= 4 && o.refinement <= 64, "refinement must be in [4, 64]");
  require(o.bumpHeight > 0 && o.bumpWidth > 0, "bump height and width must be positive");
  const bool tri = o.lattice == SyntheticLattice::Tri;
  const Lattice L = o.genus == 0   ? (tri ? sphereTriangles() : sphereQuads())
                    : o.genus == 1 ? torusLattice(tri)
                                   : plateLattice(o.genus, tri);
  const int m = o.refinement;
  const Mesh flat = refine(L, m);
  const Mesh smoothMesh(smooth(flat, L.shape, m), flat.F());
  const Positions& V0 = smoothMesh.V();
  const Positions N = vertexNormals(smoothMesh);
  const int lattice = static_cast<int>(L.V.size());

  SyntheticPattern out;
  out.genus = o.genus;
  out.lattice = o.lattice;
  {
    std::set<std::pair<int, int>> edges;
    for (const auto& f : L.F) {
      for (std::size_t k = 0; k < f.size(); ++k) edges.insert(std::minmax(f[k], f[(k + 1) % f.size()]));
    }
    double sum = 0;
    for (const auto& [a, b] : edges) sum += (V0.row(a) - V0.row(b)).norm();
    out.spacing = sum / static_cast<double>(edges.size());
  }
  const double s = out.spacing;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // (v) Crop: the elements nearest to a random one.
  std::vector<char> kept(static_cast<std::size_t>(lattice), 1);
  const int cropped = static_cast<int>(std::lround(o.crop * lattice));
  if (cropped > 0) {
    const int seed = std::uniform_int_distribution<int>(0, lattice - 1)(rng);
    std::vector<int> order(static_cast<std::size_t>(lattice));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return (V0.row(a) - V0.row(seed)).squaredNorm() < (V0.row(b) - V0.row(seed)).squaredNorm();
    });
    for (int k = 0; k < cropped; ++k) kept[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 0;
  }
  // (ii) Move: each kept element to the vertex nearest a point at a random distance in [0, δ s]
  // in a random tangent direction.
  std::vector<int> element(static_cast<std::size_t>(lattice), -1);
  std::vector<char> taken(static_cast<std::size_t>(V0.rows()), 0);
  for (int e = 0; e < lattice; ++e) {
    if (!kept[static_cast<std::size_t>(e)]) continue;
    const Eigen::Vector3d p = V0.row(e).transpose(), n = N.row(e).transpose();
    const double angle = 2 * kPi * unit(rng), r = o.delta * s * unit(rng);
    int best = e;
    if (r > 0) {
      const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      const Eigen::Vector3d target = p + r * (std::cos(angle) * t1 + std::sin(angle) * t2);
      double bestD = std::numeric_limits<double>::infinity();
      for (Eigen::Index v = 0; v < V0.rows(); ++v) {
        if (taken[static_cast<std::size_t>(v)] || V0.row(v).dot(n.transpose()) < p.dot(n) - 2 * r - s) continue;
        const double d = (V0.row(v).transpose() - target).squaredNorm();
        if (d < bestD) bestD = d, best = static_cast<int>(v);
      }
    }
    element[static_cast<std::size_t>(e)] = best;
    taken[static_cast<std::size_t>(best)] = 1;
    out.locationPoints.push_back(best);
  }
  for (const auto& f : L.F) {
    bool all = true;
    std::vector<int> corners;
    for (const int c : f) {
      all = all && kept[static_cast<std::size_t>(c)];
      corners.push_back(element[static_cast<std::size_t>(c)]);
    }
    if (all) out.patches.push_back(corners);
  }
  // (i) Extra elements: random vertices at least 0.3 s from every true element and 0.2 s from
  // each other (so that each is told apart from the pattern when scored).
  const int wanted = static_cast<int>(std::lround(o.extra * static_cast<double>(out.locationPoints.size())));
  std::uniform_int_distribution<Eigen::Index> anyVertex(0, V0.rows() - 1);
  for (long tries = 0; static_cast<int>(out.extraPoints.size()) < wanted && tries < 2000L * (wanted + 1); ++tries) {
    const Eigen::Index v = anyVertex(rng);
    bool ok = !taken[static_cast<std::size_t>(v)];
    for (std::size_t k = 0; ok && k < out.locationPoints.size(); ++k)
      ok = (V0.row(v) - V0.row(out.locationPoints[k])).norm() >= 0.3 * s;
    for (std::size_t k = 0; ok && k < out.extraPoints.size(); ++k)
      ok = (V0.row(v) - V0.row(out.extraPoints[k])).norm() >= 0.2 * s;
    if (!ok) continue;
    taken[static_cast<std::size_t>(v)] = 1;
    out.extraPoints.push_back(static_cast<int>(v));
  }
  require(static_cast<int>(out.extraPoints.size()) == wanted,
          "found room for only " + std::to_string(out.extraPoints.size()) + " of " + std::to_string(wanted) +
              " extra elements (at least 0.3 spacings from the pattern and 0.2 from each other)");
  // (iii) Scales, and the samples in random order.
  out.samples = out.locationPoints;
  out.samples.insert(out.samples.end(), out.extraPoints.begin(), out.extraPoints.end());
  std::shuffle(out.samples.begin(), out.samples.end(), rng);
  for (std::size_t k = 0; k < out.samples.size(); ++k) out.scales.push_back(o.minScale + (1 - o.minScale) * unit(rng));
  // The bumps, along the smooth surface's normals, then (iv) normal noise.
  Positions V = V0;
  for (std::size_t k = 0; k < out.samples.size(); ++k) {
    const int c = out.samples[k];
    const double h = o.bumpHeight * s * out.scales[k], sigma = o.bumpWidth * s * out.scales[k];
    for (Eigen::Index v = 0; v < V0.rows(); ++v) {
      const double d2 = (V0.row(v) - V0.row(c)).squaredNorm();
      if (d2 > 9 * sigma * sigma) continue;
      V.row(v) += h * std::exp(-d2 / (2 * sigma * sigma)) * N.row(v);
    }
  }
  if (o.noise > 0) {
    std::normal_distribution<double> g(0.0, o.noise * boundingBox(V0).diagonal());
    for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) += g(rng) * N.row(v);
  }
  out.mesh = Mesh(std::move(V), smoothMesh.F());
  return out;
}

}  // namespace nrg
