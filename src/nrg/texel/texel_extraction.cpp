// Texel extraction of Huang, Guibas & Mitra 2014, Sec. 4.1: geodesic Voronoi texels, pairwise
// similarity ICP (Chen & Medioni 1992), synchronization (eq. 15; Krishnan et al. 2005), and the
// alternating refinement of the base texel and the per-texel transforms.
#include "nrg/texel/texel_extraction.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/point_kd_tree.h"
#include "nrg/mesh/topology.h"
#include "nrg/texel/geodesic_voronoi.h"
#include "nrg/texel/transform_sync.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>

namespace nrg {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct PointSet {
  Positions P, N;
};

// The vertices of the given faces, with the mesh's vertex normals.
PointSet regionPoints(const Mesh& mesh, const Positions& normals, const std::vector<int>& faces) {
  std::set<int> ids;
  for (const int f : faces) {
    for (int c = 0; c < 3; ++c) ids.insert(mesh.F()(f, c));
  }
  PointSet s;
  s.P.resize(static_cast<Eigen::Index>(ids.size()), 3);
  s.N.resize(static_cast<Eigen::Index>(ids.size()), 3);
  Eigen::Index i = 0;
  for (const int v : ids) {
    s.P.row(i) = mesh.V().row(v);
    s.N.row(i) = normals.row(v);
    ++i;
  }
  return s;
}

// Drops faces of `keep` (ids into F, a subset of a manifold mesh's faces) until the set is a
// manifold with one edge-connected part: at a vertex where several fans of kept faces meet, only
// the largest fan stays (repeated, as a removal can pinch another vertex); then only the largest
// part stays.
void keepManifoldPart(const Faces& F, std::vector<Eigen::Index>& keep) {
  for (bool changed = true; changed;) {
    changed = false;
    std::map<int, std::vector<std::size_t>> around;  // vertex → positions in keep
    for (std::size_t i = 0; i < keep.size(); ++i) {
      for (int k = 0; k < 3; ++k) around[F(keep[i], k)].push_back(i);
    }
    std::vector<char> drop(keep.size(), 0);
    for (const auto& [v, faces] : around) {
      // Fans: faces joined through an edge (v, w), by union-find on positions in `faces`.
      std::vector<std::size_t> parent(faces.size());
      std::iota(parent.begin(), parent.end(), std::size_t{0});
      auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      std::map<int, std::size_t> firstWith;  // other vertex w → a face with edge (v, w)
      for (std::size_t j = 0; j < faces.size(); ++j) {
        for (int k = 0; k < 3; ++k) {
          const int w = F(keep[faces[j]], k);
          if (w == v) continue;
          const auto [it, fresh] = firstWith.emplace(w, j);
          if (!fresh) parent[find(j)] = find(it->second);
        }
      }
      std::map<std::size_t, int> size;
      for (std::size_t j = 0; j < faces.size(); ++j) ++size[find(j)];
      if (size.size() < 2) continue;
      std::size_t largest = size.begin()->first;
      for (const auto& [root, n] : size) {
        if (n > size[largest]) largest = root;
      }
      for (std::size_t j = 0; j < faces.size(); ++j) {
        if (find(j) != largest && !drop[faces[j]]) drop[faces[j]] = 1, changed = true;
      }
    }
    std::vector<Eigen::Index> next;
    for (std::size_t i = 0; i < keep.size(); ++i) {
      if (!drop[i]) next.push_back(keep[i]);
    }
    keep = std::move(next);
  }
  // The largest edge-connected part.
  std::map<std::pair<int, int>, std::vector<std::size_t>> byEdge;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(keep[i], k), b = F(keep[i], (k + 1) % 3);
      byEdge[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
  }
  std::vector<int> part(keep.size(), -1);
  std::vector<std::size_t> partSize;
  for (std::size_t s0 = 0; s0 < keep.size(); ++s0) {
    if (part[s0] >= 0) continue;
    const int id = static_cast<int>(partSize.size());
    partSize.push_back(0);
    std::vector<std::size_t> stack{s0};
    part[s0] = id;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++partSize.back();
      for (int k = 0; k < 3; ++k) {
        const int a = F(keep[i], k), b = F(keep[i], (k + 1) % 3);
        for (const std::size_t j : byEdge[{std::min(a, b), std::max(a, b)}]) {
          if (part[j] < 0) part[j] = id, stack.push_back(j);
        }
      }
    }
  }
  if (partSize.size() < 2) return;
  const int best = static_cast<int>(std::max_element(partSize.begin(), partSize.end()) - partSize.begin());
  std::vector<Eigen::Index> next;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (part[i] == best) next.push_back(keep[i]);
  }
  keep = std::move(next);
}

// Trims the planar regions reached from the boundary (Sec. 4.1: "removing boundary planar
// regions to retain only the characteristic geometry"). Keeps everything when the trim would
// leave less than a tenth of the faces (a texel without characteristic relief).
void trimPlanarBoundary(Positions& V, Faces& F, double tolerance, std::vector<int>& kept) {
  const auto nv = static_cast<int>(V.rows());
  std::map<std::pair<int, int>, int> edgeUse;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++edgeUse[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::vector<char> boundary(static_cast<std::size_t>(nv), 0);
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(nv));
  for (const auto& [e, n] : edgeUse) {
    adj[static_cast<std::size_t>(e.first)].push_back(e.second);
    adj[static_cast<std::size_t>(e.second)].push_back(e.first);
    if (n == 1) boundary[static_cast<std::size_t>(e.first)] = boundary[static_cast<std::size_t>(e.second)] = 1;
  }
  kept.resize(static_cast<std::size_t>(nv));
  std::iota(kept.begin(), kept.end(), 0);
  std::vector<int> bnd;
  for (int v = 0; v < nv; ++v) {
    if (boundary[static_cast<std::size_t>(v)]) bnd.push_back(v);
  }
  if (bnd.size() < 3) return;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const int v : bnd) c += V.row(v).transpose();
  c /= static_cast<double>(bnd.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const int v : bnd) {
    const Eigen::Vector3d d = V.row(v).transpose() - c;
    C += d * d.transpose();
  }
  const Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
  std::vector<char> planar(static_cast<std::size_t>(nv), 0), flooded(static_cast<std::size_t>(nv), 0);
  for (int v = 0; v < nv; ++v)
    planar[static_cast<std::size_t>(v)] = std::abs((V.row(v).transpose() - c).dot(n)) < tolerance;
  std::vector<int> stack;
  for (const int v : bnd) {
    if (planar[static_cast<std::size_t>(v)]) {
      flooded[static_cast<std::size_t>(v)] = 1;
      stack.push_back(v);
    }
  }
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (const int w : adj[static_cast<std::size_t>(v)]) {
      if (planar[static_cast<std::size_t>(w)] && !flooded[static_cast<std::size_t>(w)]) {
        flooded[static_cast<std::size_t>(w)] = 1;
        stack.push_back(w);
      }
    }
  }
  std::vector<Eigen::Index> keepFaces;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!(flooded[static_cast<std::size_t>(F(f, 0))] && flooded[static_cast<std::size_t>(F(f, 1))] &&
          flooded[static_cast<std::size_t>(F(f, 2))]))
      keepFaces.push_back(f);
  }
  keepManifoldPart(F, keepFaces);
  if (keepFaces.size() * 10 < static_cast<std::size_t>(F.rows())) return;
  std::vector<int> newId(static_cast<std::size_t>(nv), -1);
  kept.clear();
  Faces F2(static_cast<Eigen::Index>(keepFaces.size()), 3);
  for (std::size_t i = 0; i < keepFaces.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(keepFaces[i], k);
      if (newId[static_cast<std::size_t>(v)] < 0) {
        newId[static_cast<std::size_t>(v)] = static_cast<int>(kept.size());
        kept.push_back(v);
      }
      F2(static_cast<Eigen::Index>(i), k) = newId[static_cast<std::size_t>(v)];
    }
  }
  Positions V2(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) V2.row(static_cast<Eigen::Index>(i)) = V.row(kept[i]);
  V = std::move(V2);
  F = std::move(F2);
}

// The similarity alignment, checked against the rigid one from the same start. A one-sided
// closest-point energy is also lowered by shrinking the source onto a smooth part of the target;
// the scale stands only when the similarity run neither trips alignSimilarity's scale guard nor
// fails to fit clearly better than the rigid run (residual below `gain` × the rigid residual).
// Otherwise the rigid result stands and `scaled` is false. The scale must also stay within a
// factor `maxFactor` of `anchorScale` (either way), so that it cannot drift over rounds.
SimilarityIcpResult alignRigidOrSimilar(const Positions& P, const Positions& PN, const Positions& Q,
                                        const Positions& QN, const Similarity& start, const SimilarityIcpOptions& o,
                                        double gain, double anchorScale, double maxFactor, bool& scaled) {
  SimilarityIcpOptions rigid = o;
  rigid.scale = false;
  const SimilarityIcpResult r = alignSimilarity(P, PN, Q, QN, start, rigid);
  scaled = false;
  if (!o.scale) return r;
  try {
    SimilarityIcpResult s = alignSimilarity(P, PN, Q, QN, start, o);
    const double drift = s.transform.s / anchorScale;
    if (s.residual < gain * r.residual && drift <= maxFactor && drift >= 1 / maxFactor) {
      scaled = true;
      return s;
    }
  } catch (const SolverError&) {
  }
  return r;
}

TexelResult extractConnected(const Mesh& mesh, const std::vector<int>& centresIn,
                             const std::vector<std::pair<int, int>>& neighbours, const TexelOptions& o);

// Thrown by extractConnected when failed pair alignments cut texels off the reference's part.
struct Unconnected {
  std::vector<int> texels;  // their indices in the centres given
};

}  // namespace

TexelResult extractTexels(const Mesh& mesh, const std::vector<int>& centres,
                          const std::vector<std::pair<int, int>>& neighbours, const TexelOptions& o) {
  const auto n = static_cast<int>(centres.size());
  for (const auto& [a, b] : neighbours) {
    if (a < 0 || a >= n || b < 0 || b >= n || a == b)
      throw InvalidInputError("texel neighbours: bad location point index");
  }
  // Texels come from the largest connected part of the structure (the lowest first index among
  // ties); location points that failed pair alignments cut off are dropped and the part redone.
  std::vector<char> removed(static_cast<std::size_t>(n), 0);
  for (int attempt = 0;; ++attempt) {
    std::vector<int> part(static_cast<std::size_t>(n), -1);
    std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
    for (const auto& [a, b] : neighbours) {
      if (removed[static_cast<std::size_t>(a)] || removed[static_cast<std::size_t>(b)]) continue;
      adj[static_cast<std::size_t>(a)].push_back(b);
      adj[static_cast<std::size_t>(b)].push_back(a);
    }
    std::vector<int> members, best;
    for (int s = 0; s < n; ++s) {
      if (part[static_cast<std::size_t>(s)] >= 0 || removed[static_cast<std::size_t>(s)]) continue;
      members.assign(1, s);
      part[static_cast<std::size_t>(s)] = s;
      for (std::size_t k = 0; k < members.size(); ++k) {
        for (const int w : adj[static_cast<std::size_t>(members[k])]) {
          if (part[static_cast<std::size_t>(w)] < 0) {
            part[static_cast<std::size_t>(w)] = s;
            members.push_back(w);
          }
        }
      }
      if (members.size() > best.size()) best = members;
    }
    std::sort(best.begin(), best.end());
    std::vector<int> local(static_cast<std::size_t>(n), -1), sub;
    for (const int v : best) {
      local[static_cast<std::size_t>(v)] = static_cast<int>(sub.size());
      sub.push_back(centres[static_cast<std::size_t>(v)]);
    }
    std::vector<std::pair<int, int>> subNeighbours;
    for (const auto& [a, b] : neighbours) {
      if (local[static_cast<std::size_t>(a)] >= 0 && local[static_cast<std::size_t>(b)] >= 0) {
        subNeighbours.emplace_back(local[static_cast<std::size_t>(a)], local[static_cast<std::size_t>(b)]);
      }
    }
    try {
      TexelResult r = extractConnected(mesh, sub, subNeighbours, o);
      for (Texel& x : r.texels) x.locationPoint = best[static_cast<std::size_t>(x.locationPoint)];
      for (auto& [a, b] : r.neighbours) a = best[static_cast<std::size_t>(a)], b = best[static_cast<std::size_t>(b)];
      r.reference = best[static_cast<std::size_t>(r.reference)];
      r.skippedLocationPoints = n - static_cast<int>(best.size());
      return r;
    } catch (const Unconnected& u) {
      if (attempt >= 8) {
        throw SolverError("texel extraction: pair alignments keep failing (" + std::to_string(u.texels.size()) +
                          " texels cut off after " + std::to_string(attempt + 1) + " attempts)");
      }
      for (const int k : u.texels) removed[static_cast<std::size_t>(best[static_cast<std::size_t>(k)])] = 1;
    }
  }
}

namespace {

TexelResult extractConnected(const Mesh& mesh, const std::vector<int>& centresIn,
                             const std::vector<std::pair<int, int>>& neighbours, const TexelOptions& o) {
  const auto start = Clock::now();
  const auto n = static_cast<int>(centresIn.size());
  if (n < 2) throw InvalidInputError("texel extraction needs at least two location points");
  if (neighbours.empty()) throw InvalidInputError("texel extraction needs neighbouring location points (curves)");
  {
    std::set<int> seen;
    for (const int c : centresIn) {
      if (c < 0 || c >= mesh.numVertices())
        throw InvalidInputError("texel centre " + std::to_string(c) + " is not a vertex");
      if (!seen.insert(c).second) throw InvalidInputError("texel centre " + std::to_string(c) + " is listed twice");
    }
  }
  for (const auto& [a, b] : neighbours) {
    if (a < 0 || a >= n || b < 0 || b >= n || a == b)
      throw InvalidInputError("texel neighbours: bad location point index");
  }
  if (!(o.regionRadius > 0) || o.maxIterations < 1 || !(o.tolerance > 0) || !(o.planarTolerance >= 0) ||
      !(o.maxCentreShift > 0) || !(o.targetRadius > 0) || !(o.maxScaleRefinement >= 1) || !(o.fitTolerance > 0)) {
    throw InvalidInputError("texel options: need a positive region radius and tolerance, and at least one round");
  }
  TexelResult out;
  out.neighbours = neighbours;
  std::map<std::string, double> timing;
  std::vector<std::string> order;
  auto addTime = [&](const std::string& stage, double s) {
    if (!timing.count(stage)) order.push_back(stage);
    timing[stage] += s;
  };

  std::vector<int> centres = centresIn;
  std::vector<Eigen::Vector3d> anchor;  // the location points
  for (const int c : centresIn) anchor.push_back(mesh.position(c));
  double spacing = 0;
  for (const auto& [a, b] : neighbours) spacing += (mesh.position(centres[a]) - mesh.position(centres[b])).norm();
  spacing /= static_cast<double>(neighbours.size());
  if (!(spacing > 0)) throw InvalidInputError("texel extraction: the neighbouring location points coincide");
  out.spacing = spacing;
  // The reference: the texel with the most neighbours (the lowest index among ties).
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (const auto& [a, b] : neighbours) ++degree[static_cast<std::size_t>(a)], ++degree[static_cast<std::size_t>(b)];
  const int ref = static_cast<int>(std::max_element(degree.begin(), degree.end()) - degree.begin());
  out.reference = ref;
  // Node order of the synchronization: the reference first.
  std::vector<int> node(static_cast<std::size_t>(n)), texelOf(static_cast<std::size_t>(n));
  for (int i = 0, k = 1; i < n; ++i) {
    node[static_cast<std::size_t>(i)] = i == ref ? 0 : k++;
    texelOf[static_cast<std::size_t>(node[static_cast<std::size_t>(i)])] = i;
  }

  const Positions normals = vertexNormals(mesh);
  const detail::PositionCloud meshCloud{mesh.V()};
  detail::PositionTree meshTree(3, meshCloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  meshTree.buildIndex();
  GeodesicVoronoiOptions vo;
  vo.maxDistance = o.regionRadius * spacing;
  vo.threads = o.threads;

  std::vector<Similarity> T(static_cast<std::size_t>(n));
  std::vector<double> residual(static_cast<std::size_t>(n), 0.0);
  std::vector<char> scaleEstimated(static_cast<std::size_t>(n), 1), alignedOk(static_cast<std::size_t>(n), 1);
  std::vector<double> firstScale(static_cast<std::size_t>(n), 1.0);  // of the first round's synchronization
  bool haveT = false;
  GeodesicVoronoi vor;
  for (int round = 1; round <= o.maxIterations; ++round) {
    out.iterations = round;
    auto t = Clock::now();
    vor = computeGeodesicVoronoi(mesh, centres, vo);
    std::vector<PointSet> regions(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      if (vor.regionFaces[static_cast<std::size_t>(i)].empty()) {
        throw InvalidInputError("texel " + std::to_string(i) + " has no faces within the region radius");
      }
      regions[static_cast<std::size_t>(i)] = regionPoints(mesh, normals, vor.regionFaces[static_cast<std::size_t>(i)]);
    }
    // Alignment targets: the surface around each centre, past its region, so that a texel moved
    // onto it finds its closest points on the surface rather than being pulled into the region.
    std::vector<PointSet> around(static_cast<std::size_t>(n));
    detail::parallelFor(static_cast<std::size_t>(n), o.threads, [&](std::size_t i) {
      const Eigen::Vector3d c = mesh.position(centres[i]);
      const double q[3] = {c.x(), c.y(), c.z()};
      std::vector<std::pair<std::size_t, double>> found;
      nanoflann::SearchParams params;
      params.sorted = false;
      meshTree.radiusSearch(q, std::pow(o.targetRadius * spacing, 2), found, params);
      std::sort(found.begin(), found.end());
      around[i].P.resize(static_cast<Eigen::Index>(found.size()), 3);
      around[i].N.resize(static_cast<Eigen::Index>(found.size()), 3);
      for (std::size_t k = 0; k < found.size(); ++k) {
        around[i].P.row(static_cast<Eigen::Index>(k)) = mesh.V().row(static_cast<Eigen::Index>(found[k].first));
        around[i].N.row(static_cast<Eigen::Index>(k)) = normals.row(static_cast<Eigen::Index>(found[k].first));
      }
    });
    addTime("regions", since(t));

    // The first round: pairwise alignments T̄_a→b of neighbouring texels, synchronized (eq. 15).
    // Later rounds refine the transforms against the base texel (below), starting from the
    // previous round's: redoing the pairs would re-open the choices the synchronization settled.
    std::vector<Similarity> Tsync = T;
    if (!haveT) {
      t = Clock::now();
      // Moves centre a onto centre b, turning a's frame (normal, chord direction in its tangent
      // plane) onto b's: exact for a pair mirrored about the bisector of its chord, as lattice
      // neighbours are on a surface of revolution.
      auto frameGuess = [&](int a, int b) {
        Similarity guess;
        const Eigen::Vector3d na = normals.row(centres[static_cast<std::size_t>(a)]).transpose();
        const Eigen::Vector3d nb = normals.row(centres[static_cast<std::size_t>(b)]).transpose();
        const Eigen::Vector3d d =
            mesh.position(centres[static_cast<std::size_t>(b)]) - mesh.position(centres[static_cast<std::size_t>(a)]);
        const Eigen::Vector3d ta = d - d.dot(na) * na, tb = d - d.dot(nb) * nb;
        if (ta.norm() > 1e-9 * d.norm() && tb.norm() > 1e-9 * d.norm()) {
          Eigen::Matrix3d Fa, Fb;
          Fa << ta.normalized(), na.cross(ta).normalized(), na;
          Fb << tb.normalized(), nb.cross(tb).normalized(), nb;
          guess.R = Fb * Fa.transpose();
        } else {
          guess.R = Eigen::Quaterniond::FromTwoVectors(na, nb).toRotationMatrix();
        }
        guess.t = mesh.position(centres[static_cast<std::size_t>(b)]) -
                  guess.R * mesh.position(centres[static_cast<std::size_t>(a)]);
        return guess;
      };
      std::vector<RelativeSimilarity> pairs(neighbours.size());
      std::vector<char> pairScaled(neighbours.size(), 0), pairFailed(neighbours.size(), 1);
      detail::parallelFor(neighbours.size(), o.threads, [&](std::size_t k) {
        const auto [a, b] = neighbours[k];
        const PointSet& A = regions[static_cast<std::size_t>(a)];
        const PointSet& B = around[static_cast<std::size_t>(b)];
        const Similarity guess = frameGuess(a, b);
        pairs[k] = {node[static_cast<std::size_t>(a)], node[static_cast<std::size_t>(b)], guess, 0.0};
        bool scaled = true;
        try {
          pairs[k].T =
              alignRigidOrSimilar(A.P, A.N, B.P, B.N, guess, o.icp, o.scaleGain, 1.0, o.icp.maxScaleChange, scaled)
                  .transform;
        } catch (const SolverError&) {
          return;  // a failed pair is left out of the synchronization (weight 0)
        }
        pairs[k].weight = 1.0;
        pairFailed[k] = 0;
        pairScaled[k] = scaled;
      });
      out.failedPairs = static_cast<int>(std::count(pairFailed.begin(), pairFailed.end(), 1));
      out.rigidPairs = static_cast<int>(neighbours.size()) - out.failedPairs -
                       static_cast<int>(std::count(pairScaled.begin(), pairScaled.end(), 1));
      if (out.failedPairs == static_cast<int>(neighbours.size())) {
        throw SolverError("texel extraction: no pair of neighbouring texels could be aligned");
      }
      addTime("pairwise ICP", since(t));

      t = Clock::now();
      SimilaritySyncOptions so;
      so.lengthScale = spacing;
      for (int k = 0; k < n; ++k) {
        const int v = centres[static_cast<std::size_t>(texelOf[static_cast<std::size_t>(k)])];
        so.positions.push_back(mesh.position(v));
        so.normals.push_back(normals.row(v).transpose());
      }
      std::vector<RelativeSimilarity> aligned;
      for (const RelativeSimilarity& p : pairs) {
        if (p.weight > 0) aligned.push_back(p);
      }
      const SimilaritySyncResult sync = synchronizeSimilarities(n, aligned, so);
      out.syncResidual = sync.residual;
      out.outlierPairs = sync.outlierPairs;
      // Texels the aligned pairs do not reach are cut off: the caller drops them and redoes the part.
      Unconnected lost;
      for (int k = 0; k < n; ++k) {
        if (!sync.reached[static_cast<std::size_t>(k)]) lost.texels.push_back(texelOf[static_cast<std::size_t>(k)]);
      }
      if (!lost.texels.empty()) throw lost;
      Tsync.assign(static_cast<std::size_t>(n), Similarity{});
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(node[static_cast<std::size_t>(i)]);
        Tsync[static_cast<std::size_t>(i)] = sync.transforms[k];
      }
      if (!o.icp.scale) {
        for (Similarity& x : Tsync) x.s = 1;  // rigid texels: the synchronization's scales are round-off
      }
      for (int i = 0; i < n; ++i) firstScale[static_cast<std::size_t>(i)] = Tsync[static_cast<std::size_t>(i)].s;
      addTime("synchronization", since(t));
    }

    // Base texel: the reference texel's submesh, each vertex moved along its normal by the median
    // of its offsets to the tangent planes of the nearest points of the well-fitted texels,
    // brought into the reference frame by T_i⁻¹ (a normal displacement: moving to the nearest
    // points themselves would drift tangentially towards the sparser samples and cut across the
    // relief; the median keeps a poorly fitted texel from deforming the base); then trimmed.
    t = Clock::now();
    Positions baseV;
    Faces baseF;
    const Submesh region = submeshOfFaces(mesh, vor.regionFaces[static_cast<std::size_t>(ref)]);
    baseV = region.V;
    baseF = region.F;
    {
      // Offsets along the base's own normals, one list per base vertex (the reference's is 0).
      const Positions ownN = areaWeightedNormals(baseV, baseF);
      std::vector<std::vector<double>> offsets(static_cast<std::size_t>(baseV.rows()), std::vector<double>{0.0});
      // Texels merge only when the last round fitted them well (within twice the median residual).
      double fitBound = std::numeric_limits<double>::infinity();
      if (haveT) {
        std::vector<double> fits;
        for (const double x : residual) {
          if (std::isfinite(x)) fits.push_back(x);
        }
        if (!fits.empty()) {
          std::nth_element(fits.begin(), fits.begin() + static_cast<std::ptrdiff_t>(fits.size() / 2), fits.end());
          fitBound = 2 * fits[fits.size() / 2];
        }
      }
      const double near2 = std::pow(0.05 * spacing, 2);
      for (int i = 0; i < n; ++i) {
        if (i == ref || !alignedOk[static_cast<std::size_t>(i)] || !(residual[static_cast<std::size_t>(i)] <= fitBound))
          continue;
        const Similarity inv = Tsync[static_cast<std::size_t>(i)].inverse();
        const PointSet& Ri = regions[static_cast<std::size_t>(i)];
        Positions Q(Ri.P.rows(), 3);
        for (Eigen::Index k = 0; k < Q.rows(); ++k) Q.row(k) = inv.apply(Ri.P.row(k).transpose()).transpose();
        const detail::PositionCloud cloud{Q};
        detail::PositionTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
        tree.buildIndex();
        for (Eigen::Index v = 0; v < baseV.rows(); ++v) {
          const double q[3] = {baseV(v, 0), baseV(v, 1), baseV(v, 2)};
          std::size_t id = 0;
          double d2 = 0;
          if (tree.knnSearch(q, 1, &id, &d2) == 1 && d2 < near2) {
            const auto k = static_cast<Eigen::Index>(id);
            const Eigen::Vector3d nq = inv.rotate(Ri.N.row(k).transpose());
            const Eigen::Vector3d nx = ownN.row(v).transpose();
            const double cosine = nq.dot(nx);
            if (cosine < 0.5) continue;
            // Where the line x + t n_x meets the tangent plane of the nearest point.
            offsets[static_cast<std::size_t>(v)].push_back((Q.row(k).transpose() - baseV.row(v).transpose()).dot(nq) /
                                                           cosine);
          }
        }
      }
      for (Eigen::Index v = 0; v < baseV.rows(); ++v) {
        std::vector<double>& d = offsets[static_cast<std::size_t>(v)];
        std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
        baseV.row(v) += d[d.size() / 2] * ownN.row(v);
      }
    }
    std::vector<int> keptVertex;
    trimPlanarBoundary(baseV, baseF, o.planarTolerance * spacing, keptVertex);
    // The base texel's centre: the reference centre's vertex if it survived the trim.
    Eigen::Vector3d baseCentre = baseV.colwise().mean().transpose();
    {
      const int centreLocal = region.local(centres[static_cast<std::size_t>(ref)]);
      const auto it = std::find(keptVertex.begin(), keptVertex.end(), centreLocal);
      if (it != keptVertex.end()) baseCentre = baseV.row(it - keptVertex.begin()).transpose();
    }
    const Positions baseN = areaWeightedNormals(baseV, baseF);
    addTime("base texel", since(t));

    // Re-estimate every texel: the base texel moved by T_i, aligned to the surface around it.
    t = Clock::now();
    std::vector<Similarity> Tnew(static_cast<std::size_t>(n));
    std::vector<double> resNew(static_cast<std::size_t>(n));
    std::vector<char> scaledNew(static_cast<std::size_t>(n), 1), alignedNew(static_cast<std::size_t>(n), 1);
    detail::parallelFor(static_cast<std::size_t>(n), o.threads, [&](std::size_t i) {
      const PointSet& R = around[i];
      SimilarityIcpOptions io = o.icp;
      bool scaled = true;
      SimilarityIcpResult r;
      if (static_cast<int>(i) == ref) {  // the reference frame stays: measure only
        io.maxIterations = 1;
        r = alignSimilarity(baseV, baseN, R.P, R.N, Similarity{}, io);
        r.transform = Similarity{};
        scaled = o.icp.scale;  // its scale is 1 by definition; "estimated" when scales are
      } else {
        try {
          r = alignRigidOrSimilar(baseV, baseN, R.P, R.N, Tsync[i], io, o.scaleGain, firstScale[i],
                                  o.maxScaleRefinement, scaled);
          if ((r.transform.apply(baseCentre) - anchor[i]).norm() > o.maxCentreShift * spacing)
            throw SolverError("the texel slid off its location point");
        } catch (const SolverError&) {  // the synchronized transform stands, unrefined
          r.transform = Tsync[i];
          r.residual = std::numeric_limits<double>::quiet_NaN();
          scaled = false;
          alignedNew[i] = 0;
        }
      }
      Tnew[i] = r.transform;
      resNew[i] = r.residual;
      scaledNew[i] = scaled;
    });
    // The change: how far any point of the base texel, placed on any texel, moved off its
    // previous placement along the placed normal (relative to the spacing). Motion within the
    // placed surface, such as a turn about the axis of a round bump, which the geometry does not
    // fix and ICP may drift along, does not count.
    double change = std::numeric_limits<double>::infinity();
    if (haveT) {
      change = 0;
      for (int i = 0; i < n; ++i) {
        const Similarity& a = T[static_cast<std::size_t>(i)];
        const Similarity& b = Tnew[static_cast<std::size_t>(i)];
        for (Eigen::Index v = 0; v < baseV.rows(); ++v) {
          const Eigen::Vector3d x = baseV.row(v).transpose();
          const Eigen::Vector3d nrm = b.rotate(baseN.row(v).transpose());
          change = std::max(change, std::abs((b.apply(x) - a.apply(x)).dot(nrm)));
        }
      }
      change /= spacing;
    }
    out.change = change;
    T = Tnew;
    residual = resNew;
    scaleEstimated = scaledNew;
    alignedOk = alignedNew;
    haveT = true;
    // New centres: the mesh vertex nearest to the moved base centre. A centre stays where it is
    // when it is within a tenth of the spacing of the moved base centre already (so that it does
    // not flip between two vertices from round to round), when two would meet, or when the moved
    // base centre is farther than maxCentreShift from the location point.
    std::vector<int> moved = centres;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d x = T[static_cast<std::size_t>(i)].apply(baseCentre);
      if ((x - anchor[static_cast<std::size_t>(i)]).norm() > o.maxCentreShift * spacing) continue;
      if ((x - mesh.position(centres[static_cast<std::size_t>(i)])).norm() < 0.1 * spacing) continue;
      const double q[3] = {x.x(), x.y(), x.z()};
      std::size_t id = 0;
      double d2 = 0;
      if (meshTree.knnSearch(q, 1, &id, &d2) == 1) moved[static_cast<std::size_t>(i)] = static_cast<int>(id);
    }
    if (std::set<int>(moved.begin(), moved.end()).size() == moved.size()) centres = moved;
    out.baseV = baseV;
    out.baseF = baseF;
    addTime("re-estimation", since(t));
    if (change < o.tolerance) {
      out.converged = true;
      break;
    }
  }
  // The regions of the final centres.
  auto t = Clock::now();
  vor = computeGeodesicVoronoi(mesh, centres, vo);
  addTime("regions", since(t));
  out.texels.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Texel& x = out.texels[static_cast<std::size_t>(i)];
    x.centre = centres[static_cast<std::size_t>(i)];
    x.locationPoint = i;
    x.faces = vor.regionFaces[static_cast<std::size_t>(i)];
    x.transform = T[static_cast<std::size_t>(i)];
    x.icpResidual = residual[static_cast<std::size_t>(i)];
    x.scaleEstimated = scaleEstimated[static_cast<std::size_t>(i)] != 0;
    x.aligned = alignedOk[static_cast<std::size_t>(i)] != 0;
  }
  {
    Eigen::Vector3d mean = out.baseV.colwise().mean().transpose();
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (Eigen::Index v = 0; v < out.baseV.rows(); ++v) {
      const Eigen::Vector3d d = out.baseV.row(v).transpose() - mean;
      C += d * d.transpose();
    }
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues()[0];
    out.relief =
        out.baseV.rows() > 0 ? std::sqrt(std::max(0.0, smallest) / static_cast<double>(out.baseV.rows())) : 0.0;
  }
  out.fittedTexels = static_cast<int>(std::count_if(out.texels.begin(), out.texels.end(), [&](const Texel& x) {
    return x.aligned && x.icpResidual <= o.fitTolerance * out.relief;
  }));
  const int alignedPairs = static_cast<int>(neighbours.size()) - out.failedPairs;
  out.consistent = 4 * out.outlierPairs <= alignedPairs && 4 * out.fittedTexels >= 3 * n;
  for (const auto& s : order) out.timings.emplace_back(s, timing[s]);
  out.timings.emplace_back("total", since(start));
  return out;
}

}  // namespace

}  // namespace nrg
