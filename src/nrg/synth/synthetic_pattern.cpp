// Synthetic near-regular patterns for the robustness study of Huang, Guibas & Mitra 2014, Sec. 5
// (Fig. 13–14): a coarse lattice mesh of genus 0–3 refined and smoothed into a surface, Gaussian
// bumps as the texture elements at its vertices, and the paper's modifications (i)–(v).
// Smoothing of the joins between tori: Taubin, "A signal processing approach to fair surface
// design" (1995).
#include "nrg/synth/synthetic_pattern.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/taubin_smoothing.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

namespace nrg {

namespace {

constexpr double kPi = std::numbers::pi;

enum class Shape { Sphere, Torus, Chain };

// A thin tube: a lattice regular in the conformal coordinates has its scale vary as R + r cos v,
// over the four rows below from 0.80 to 1.14, so that its elements stay about evenly spaced, as
// in a near-regular pattern (with r = 0.45 the scale would vary 2.6 times).
constexpr double kTorusR = 1.0, kTorusr = 0.25;

// A coarse polygon mesh: its vertices are the lattice points, its faces the lattice patches.
struct Lattice {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::vector<int>> F;  // 3 or 4 corners, counter-clockwise seen from outside
  Shape shape = Shape::Sphere;
  // A chain of tori: per face, the torus it lies on (its centre's x), or −1 for a face of a tube
  // that joins two tori.
  std::vector<int> faceTorus;
  std::vector<double> torusCentre;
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
      // Quads: half a step off u = 0, so that a face is centred at u = 0 (and at u = π), where a
      // chain of tori joins them.
      const double shift = triangles ? (j % 2 == 1 ? 0.5 : 0.0) : 0.5;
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

// g tori in a row along x (genus g), each the mirror image of the one before across the plane
// halfway between their centres. Where two tori face each other, each loses the face nearest the
// other, and a short tube of quads (split in two for a tri lattice) joins the two holes' corners:
// the lattice is the torus's everywhere but at the 2 × 4 (quad) or 2 × 3 (tri) corners of the
// joins, whose valence grows by one (quads) or two (triangles). The tubes are as thick as the
// tori's, several spacings around, so that the surface near every element looks as it does on
// the torus (the plates of unit blocks these replace had tubes one spacing across).
Lattice chainLattice(int genus, bool triangles) {
  const Lattice torus = torusLattice(triangles);
  // The gap between the facing holes is about one spacing (the torus's is 0.39–0.45).
  double outer = 0;
  for (const auto& p : torus.V) outer = std::max(outer, p.x());
  const double step = 2 * outer + 0.42;
  Lattice L;
  L.shape = Shape::Chain;
  std::vector<std::vector<int>> faces;
  std::vector<int> owner;
  for (int k = 0; k < genus; ++k) {
    const auto base = static_cast<int>(L.V.size());
    const bool mirrored = k % 2 == 1;  // torus k is torus k − 1 mirrored across x = (k − ½) step
    for (const auto& p : torus.V) L.V.emplace_back(k * step + (mirrored ? -p.x() : p.x()), p.y(), p.z());
    for (const auto& f : torus.F) {
      std::vector<int> g;
      for (const int c : f) g.push_back(base + c);
      if (mirrored) std::reverse(g.begin(), g.end());  // a mirror image reverses the loops
      faces.push_back(g);
      owner.push_back(k);
    }
    L.torusCentre.push_back(k * step);
  }
  const auto centroidX = [&](const std::vector<int>& f) {
    double x = 0;
    for (const int c : f) x += L.V[static_cast<std::size_t>(c)].x();
    return x / static_cast<double>(f.size());
  };
  std::vector<char> removed(faces.size(), 0);
  std::vector<std::vector<int>> tubes;
  for (int k = 0; k + 1 < genus; ++k) {
    // Torus k's face farthest along +x, and its mirror image on torus k + 1.
    std::size_t a = faces.size();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (owner[f] == k && !removed[f] && (a == faces.size() || centroidX(faces[f]) > centroidX(faces[a]))) a = f;
    }
    // Vertex i of torus k + 1 is the mirror image of vertex i of torus k.
    const auto nv = static_cast<int>(torus.V.size());
    const auto mirrorOf = [nv](int v) { return v + nv; };
    std::vector<int> mirrored;
    for (const int c : faces[a]) mirrored.push_back(mirrorOf(c));
    std::vector<int> key = mirrored;
    std::reverse(key.begin(), key.end());
    std::size_t b = faces.size();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (owner[f] != k + 1) continue;
      std::vector<int> g = faces[f];
      for (std::size_t r = 0; r < g.size() && b == faces.size(); ++r) {
        if (g == key) b = f;
        std::rotate(g.begin(), g.begin() + 1, g.end());
      }
    }
    if (b == faces.size()) throw std::logic_error("synthetic pattern: a chain of tori has no mirrored face to join");
    removed[a] = removed[b] = 1;
    const std::vector<int>& hole = faces[a];
    const std::size_t n = hole.size();
    for (std::size_t q = 0; q < n; ++q) {
      const int a0 = hole[q], a1 = hole[(q + 1) % n], b0 = mirrored[q], b1 = mirrored[(q + 1) % n];
      if (triangles) {
        tubes.push_back({a0, a1, b1});
        tubes.push_back({a0, b1, b0});
      } else {
        tubes.push_back({a0, a1, b1, b0});
      }
    }
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (removed[f]) continue;
    L.F.push_back(faces[f]);
    L.faceTorus.push_back(owner[f]);
  }
  for (const auto& t : tubes) {
    L.F.push_back(t);
    L.faceTorus.push_back(-1);
  }
  return L;
}

// A refined lattice: the mesh, and per triangle the lattice face it lies in.
struct Refined {
  Mesh mesh;
  std::vector<int> latticeFace;
};

// Refines every lattice face into m × m cells (triangles into m² triangles) with shared edge
// points. Lattice vertex k stays vertex k. Positions are interpolated linearly.
Refined refine(const Lattice& L, int m) {
  std::vector<Eigen::Vector3d> P = L.V;
  std::vector<Eigen::Vector3i> T;
  std::vector<int> owner;                        // per triangle of T: its lattice face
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
    owner.resize(T.size(), static_cast<int>(&f - L.F.data()));
  }
  Positions V(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  Faces F(static_cast<Eigen::Index>(T.size()), 3);
  for (std::size_t i = 0; i < T.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = T[i].transpose();
  return {Mesh(std::move(V), std::move(F)), std::move(owner)};
}

// The point of the torus centred at (cx, 0, 0) (axis z) nearest to p.
Eigen::Vector3d ontoTorus(const Eigen::Vector3d& p, double cx) {
  const Eigen::Vector3d q(p.x() - cx, p.y(), p.z());
  const double u = std::atan2(q.y(), q.x());
  const Eigen::Vector3d c(kTorusR * std::cos(u), kTorusR * std::sin(u), 0);
  const Eigen::Vector3d onto = c + kTorusr * (q - c).normalized();
  return {onto.x() + cx, onto.y(), onto.z()};
}

// Moves the refined points onto the smooth surface: the unit sphere, the torus, or (a chain of
// tori) each torus's points onto it, then the joining tubes and the rings of cells around them
// (half a lattice face wide) smoothed into necks by Taubin λ|μ steps, the rest held fixed.
Positions smooth(const Refined& refined, const Lattice& L, int m) {
  const Mesh& mesh = refined.mesh;
  Positions V = mesh.V();
  if (L.shape == Shape::Sphere) {
    V.rowwise().normalize();
    return V;
  }
  if (L.shape == Shape::Torus) {
    for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) = ontoTorus(V.row(v).transpose(), 0).transpose();
    return V;
  }
  std::vector<int> torusOf(static_cast<std::size_t>(V.rows()), -1);
  std::vector<char> free(static_cast<std::size_t>(V.rows()), 0);
  for (Eigen::Index t = 0; t < mesh.F().rows(); ++t) {
    const int k = L.faceTorus[static_cast<std::size_t>(refined.latticeFace[static_cast<std::size_t>(t)])];
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::size_t>(mesh.F()(t, c));
      if (k < 0) {
        free[v] = 1;
      } else {
        torusOf[v] = k;
      }
    }
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const int k = torusOf[static_cast<std::size_t>(v)];
    if (k >= 0 && !free[static_cast<std::size_t>(v)])
      V.row(v) = ontoTorus(V.row(v).transpose(), L.torusCentre[static_cast<std::size_t>(k)]).transpose();
  }
  for (int ring = 0; ring < m / 2; ++ring) {  // grow the free band by one ring
    std::vector<char> next = free;
    for (Eigen::Index f = 0; f < mesh.F().rows(); ++f) {
      bool any = false;
      for (int k = 0; k < 3; ++k) any = any || free[static_cast<std::size_t>(mesh.F()(f, k))];
      if (!any) continue;
      for (int k = 0; k < 3; ++k) next[static_cast<std::size_t>(mesh.F()(f, k))] = 1;
    }
    free = std::move(next);
  }
  TaubinSmoothingOptions so;
  so.iterations = m * m;
  so.passBand = 1 / so.lambda - 1 / 0.6732;  // μ = −0.6732, the steps the study was measured with
  so.fixed.resize(free.size());
  for (std::size_t v = 0; v < free.size(); ++v) so.fixed[v] = free[v] ? 0 : 1;
  return computeTaubinSmoothing(Mesh(V, mesh.F()), so).V;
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
                                   : chainLattice(o.genus, tri);
  const int m = o.refinement;
  const Refined flat = refine(L, m);
  const Mesh smoothMesh(smooth(flat, L, m), flat.mesh.F());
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
