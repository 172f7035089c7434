// Polygon-soup validation and orientation (breadth-first propagation of a consistent orientation
// over manifold edges, as in Botsch et al., "Polygon Mesh Processing", 2010, ch. 3), and ear
// clipping for polygon faces (Meisters 1975).
#include "nrg/mesh/validation.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/topology.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>
#include <tuple>

namespace nrg {

const char* severityName(Severity s) {
  switch (s) {
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "unknown";
}

bool ValidationReport::ok() const {
  return std::none_of(findings.begin(), findings.end(), [](const Finding& f) { return f.severity == Severity::Error; });
}

std::string ValidationReport::errorMessage() const {
  std::string out;
  for (const auto& f : findings) {
    if (f.severity != Severity::Error) continue;
    if (!out.empty()) out += '\n';
    out += source + ": " + f.message;
  }
  return out;
}

void ValidationReport::throwIfError() const {
  if (ok()) return;
  const bool topology = std::any_of(findings.begin(), findings.end(), [](const Finding& f) {
    return f.severity == Severity::Error && (f.code == "non_manifold_edge" || f.code == "non_manifold_vertex" ||
                                             f.code == "non_orientable" || f.code == "inconsistent_orientation");
  });
  if (topology) throw TopologyError(errorMessage());
  throw InvalidInputError(errorMessage());
}

std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<std::array<double, 3>>& corners) {
  const int n = static_cast<int>(corners.size());
  std::vector<std::array<int, 3>> tris;
  if (n < 3) return tris;
  auto fan = [&]() {
    tris.clear();
    for (int i = 1; i + 1 < n; ++i) tris.push_back({0, i, i + 1});
    return tris;
  };
  if (n == 3 || n > 256) return fan();

  // Newell normal and a right-handed basis of its plane.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const auto& a = corners[i];
    const auto& b = corners[(i + 1) % n];
    normal +=
        Eigen::Vector3d((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
  }
  if (!(normal.norm() > 0)) return fan();
  normal.normalize();
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d w = normal.cross(u);
  std::vector<Eigen::Vector2d> p(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q(corners[i][0], corners[i][1], corners[i][2]);
    p[i] = {q.dot(u), q.dot(w)};
  }
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };

  std::vector<int> ring(n);
  std::iota(ring.begin(), ring.end(), 0);
  while (ring.size() > 3) {
    const int m = static_cast<int>(ring.size());
    bool clipped = false;
    for (int i = 0; i < m && !clipped; ++i) {
      const int a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
      if (cross(p[a], p[b], p[c]) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for (int j : ring) {
        if (j == a || j == b || j == c) continue;
        if (cross(p[a], p[b], p[j]) >= 0 && cross(p[b], p[c], p[j]) >= 0 && cross(p[c], p[a], p[j]) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.push_back({a, b, c});
      ring.erase(ring.begin() + i);
      clipped = true;
    }
    if (!clipped) return fan();
  }
  tris.push_back({ring[0], ring[1], ring[2]});
  return tris;
}

namespace {

struct Dsu {
  std::vector<int> parent;
  explicit Dsu(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

std::string idList(const std::vector<std::int64_t>& ids, std::int64_t count) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  if (count > static_cast<std::int64_t>(ids.size())) s += ", ...";
  return s;
}

/// Collects the elements of one finding class, then emits it.
class FindingBuilder {
 public:
  FindingBuilder(std::string code, Severity sev, int maxListed)
      : code_(std::move(code)), sev_(sev), maxListed_(maxListed) {}
  void add(std::int64_t id, const std::string& detail = {}) {
    if (count_ == 0) firstDetail_ = detail;
    if (static_cast<int>(ids_.size()) < maxListed_) ids_.push_back(id);
    ++count_;
  }
  [[nodiscard]] std::int64_t count() const { return count_; }
  /// Emits the finding; `what` is the plural noun and `advice` says what to do.
  void emit(ValidationReport& r, const std::string& what, const std::string& advice) const {
    if (count_ == 0) return;
    Finding f;
    f.code = code_;
    f.severity = sev_;
    f.count = count_;
    f.elements = ids_;
    f.message = std::to_string(count_) + " " + what + " (" + idList(ids_, count_) + ")";
    if (!firstDetail_.empty()) f.message += "; first: " + firstDetail_;
    if (!advice.empty()) f.message += ". " + advice;
    r.findings.push_back(std::move(f));
  }

 private:
  std::string code_;
  Severity sev_;
  int maxListed_;
  std::vector<std::int64_t> ids_;
  std::int64_t count_ = 0;
  std::string firstDetail_;
};

struct Tri {
  std::array<int, 3> v;
  int polygon;
};

}  // namespace

MeshBuildResult buildMesh(const PolygonSoup& soup, const std::string& source, const MeshBuildOptions& opt) {
  MeshBuildResult result;
  ValidationReport& report = result.report;
  report.source = source;
  const int lim = opt.maxListed;

  if (soup.points.size() >= static_cast<std::size_t>(INT_MAX) ||
      soup.polygons.size() >= static_cast<std::size_t>(INT_MAX / 3)) {
    report.findings.push_back(
        {"too_large", Severity::Error, "the mesh has more elements than nrg supports (2^31)", 1, {}});
    return result;
  }
  const int np = static_cast<int>(soup.points.size());
  result.inputVertexCount = np;
  std::vector<int> pointOf(static_cast<std::size_t>(np));  // point id → input point (copies are added by splitting)
  std::iota(pointOf.begin(), pointOf.end(), 0);

  FindingBuilder nonFinite("non_finite_coordinate", Severity::Error, lim);
  for (int i = 0; i < np; ++i) {
    const auto& p = soup.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) nonFinite.add(i);
  }
  nonFinite.emit(report, "vertices with NaN or infinite coordinates",
                 "Fix or remove these vertices (and the faces that use them)");

  FindingBuilder outOfRange("index_out_of_range", Severity::Error, lim);
  FindingBuilder tooFew("too_few_corners", Severity::Error, lim);
  FindingBuilder degenerate("degenerate_face", Severity::Error, lim);
  std::vector<Tri> tris;
  tris.reserve(soup.polygons.size());
  std::int64_t triangulated = 0;
  for (std::size_t pi = 0; pi < soup.polygons.size(); ++pi) {
    const auto& poly = soup.polygons[pi];
    const int polygon = static_cast<int>(pi);
    if (poly.size() < 3) {
      tooFew.add(polygon, "polygon " + std::to_string(polygon) + " has " + std::to_string(poly.size()) + " corners");
      continue;
    }
    bool inRange = true;
    for (const auto id : poly) {
      if (id < 0 || id >= np) {
        if (inRange) {
          outOfRange.add(polygon, "face " + std::to_string(polygon) + " refers to vertex " + std::to_string(id) +
                                      " of " + std::to_string(np));
        }
        inRange = false;
      }
    }
    if (!inRange) continue;
    if (poly.size() == 3) {
      tris.push_back({{static_cast<int>(poly[0]), static_cast<int>(poly[1]), static_cast<int>(poly[2])}, polygon});
      continue;
    }
    ++triangulated;
    std::vector<std::array<double, 3>> corners;
    corners.reserve(poly.size());
    for (const auto id : poly) corners.push_back(soup.points[static_cast<std::size_t>(id)]);
    for (const auto& t : triangulatePolygon(corners)) {
      tris.push_back(
          {{static_cast<int>(poly[t[0]]), static_cast<int>(poly[t[1]]), static_cast<int>(poly[t[2]])}, polygon});
    }
  }
  outOfRange.emit(report, "faces refer to vertices that do not exist", "Remove these faces or the bad ids");
  tooFew.emit(report, "faces have fewer than 3 corners", "Remove these faces");
  if (triangulated > 0) {
    report.findings.push_back({"polygons_triangulated",
                               Severity::Info,
                               std::to_string(triangulated) + " polygons with more than 3 corners were triangulated",
                               triangulated,
                               {}});
  }

  // Degenerate faces: repeated corners or (numerically) zero area.
  std::vector<Tri> good;
  good.reserve(tris.size());
  for (const Tri& t : tris) {
    const auto& [a, b, c] = t.v;
    const std::string desc = "face " + std::to_string(t.polygon) + " (vertices " + std::to_string(a) + ", " +
                             std::to_string(b) + ", " + std::to_string(c) + ")";
    if (a == b || b == c || c == a) {
      degenerate.add(t.polygon, desc + " repeats a vertex");
      continue;
    }
    const Eigen::Vector3d pa(soup.points[a].data()), pb(soup.points[b].data()), pc(soup.points[c].data());
    const double area2 = (pb - pa).cross(pc - pa).norm();
    const double longest = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
    if (std::isfinite(area2) && !(area2 > opt.degenerateTolerance * longest)) {
      degenerate.add(t.polygon, desc + " has zero area");
      continue;
    }
    good.push_back(t);
  }
  degenerate.emit(report, "degenerate (zero-area) faces",
                  "Remove them, e.g. with MeshLab's 'Remove Zero Area Faces' or "
                  "'Remove Duplicate Vertices' filters");

  // Duplicate faces: the same three vertices, in any order.
  {
    FindingBuilder dup("duplicate_face", Severity::Error, lim);
    std::vector<std::pair<std::array<int, 3>, int>> keys(good.size());
    for (std::size_t i = 0; i < good.size(); ++i) {
      auto k = good[i].v;
      std::sort(k.begin(), k.end());
      keys[i] = {k, static_cast<int>(i)};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<char> drop(good.size(), 0);
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first == keys[i - 1].first) {
        const int first = good[static_cast<std::size_t>(keys[i - 1].second)].polygon;
        const int second = good[static_cast<std::size_t>(keys[i].second)].polygon;
        dup.add(second, "face " + std::to_string(second) + " repeats face " + std::to_string(first));
        drop[static_cast<std::size_t>(keys[i].second)] = 1;
      }
    }
    dup.emit(report, "duplicate faces", "Remove the duplicates (MeshLab: 'Remove Duplicate Faces')");
    std::size_t out = 0;
    for (std::size_t i = 0; i < good.size(); ++i) {
      if (!drop[i]) good[out++] = good[i];
    }
    good.resize(out);
  }

  // Edge incidences of the remaining triangles.
  const int nt = static_cast<int>(good.size());
  struct EdgeUse {
    int lo, hi, h;  // h = 3 t + k: the halfedge from v[k] to v[k+1] of triangle t
  };
  std::vector<EdgeUse> uses(static_cast<std::size_t>(3) * nt);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = good[t].v[k], b = good[t].v[(k + 1) % 3];
      uses[3 * t + k] = {std::min(a, b), std::max(a, b), 3 * t + k};
    }
  }
  std::sort(uses.begin(), uses.end(),
            [](const EdgeUse& x, const EdgeUse& y) { return std::tie(x.lo, x.hi, x.h) < std::tie(y.lo, y.hi, y.h); });
  auto tailOf = [&](int h) { return good[h / 3].v[h % 3]; };

  FindingBuilder nmEdge("non_manifold_edge", Severity::Error, lim);
  struct EdgePair {
    int h0, h1, lo, hi;  // the two halfedges of a manifold interior edge, and its end vertices
  };
  std::vector<EdgePair> pairs;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i > 2) {
      std::string faces;
      for (std::size_t k = i; k < j && k < i + 4; ++k)
        faces += (k > i ? ", " : "") + std::to_string(good[uses[k].h / 3].polygon);
      nmEdge.add(good[uses[i].h / 3].polygon, "edge (" + std::to_string(uses[i].lo) + ", " +
                                                  std::to_string(uses[i].hi) + ") is shared by " +
                                                  std::to_string(j - i) + " faces (" + faces + ")");
    } else if (j - i == 2) {
      pairs.push_back({uses[i].h, uses[i + 1].h, uses[i].lo, uses[i].hi});
    }
    i = j;
  }
  nmEdge.emit(report, "non-manifold edges (shared by more than two faces)",
              "Split these edges or remove the extra faces (MeshLab: 'Repair non Manifold Edges')");

  // Orientation: propagate a consistent orientation across manifold edges.
  std::vector<std::vector<std::pair<int, bool>>> adj(static_cast<std::size_t>(nt));  // (neighbour, same direction)
  for (const auto& [h0, h1, lo, hi] : pairs) {
    const bool same = tailOf(h0) == tailOf(h1);
    adj[h0 / 3].emplace_back(h1 / 3, same);
    adj[h1 / 3].emplace_back(h0 / 3, same);
  }
  std::vector<int> flip(nt, -1);
  std::int64_t flipped = 0;
  FindingBuilder nonOrientable("non_orientable", Severity::Error, lim);
  for (int seed = 0; seed < nt; ++seed) {
    if (flip[seed] != -1) continue;
    std::vector<int> members{seed};
    flip[seed] = 0;
    bool conflict = false;
    for (std::size_t q = 0; q < members.size(); ++q) {
      const int t = members[q];
      for (const auto& [g, same] : adj[t]) {
        const int want = flip[t] ^ static_cast<int>(same);
        if (flip[g] == -1) {
          flip[g] = want;
          members.push_back(g);
        } else if (flip[g] != want) {
          conflict = true;
        }
      }
    }
    if (conflict) {
      nonOrientable.add(good[seed].polygon, "the component containing face " + std::to_string(good[seed].polygon) +
                                                " is a non-orientable surface (like a Moebius strip)");
      continue;
    }
    const auto nflip = std::count_if(members.begin(), members.end(), [&](int t) { return flip[t] == 1; });
    if (2 * nflip > static_cast<std::int64_t>(members.size())) {
      for (int t : members) flip[t] ^= 1;
    }
    flipped += std::count_if(members.begin(), members.end(), [&](int t) { return flip[t] == 1; });
  }
  nonOrientable.emit(report, "non-orientable components",
                     "nrg needs an orientable surface; cut the surface along a curve that makes it orientable");
  if (flipped > 0 && nonOrientable.count() == 0) {
    if (opt.orient) {
      report.findings.push_back({"reoriented",
                                 Severity::Warning,
                                 std::to_string(flipped) + " faces were flipped to make the orientation consistent",
                                 flipped,
                                 {}});
    } else {
      report.findings.push_back({"inconsistent_orientation",
                                 Severity::Error,
                                 std::to_string(flipped) +
                                     " faces are oriented against their neighbours. Re-orient "
                                     "the faces consistently (MeshLab: 'Re-Orient all faces coherently')",
                                 flipped,
                                 {}});
    }
  }
  for (int t = 0; t < nt; ++t) {
    if (flip[t] == 1) std::swap(good[t].v[1], good[t].v[2]);
  }

  // Non-manifold vertices: the corners at a vertex must form one fan across shared edges.
  {
    Dsu dsu(3 * nt);
    auto corner = [&](int t, int v) {
      for (int k = 0; k < 3; ++k) {
        if (good[t].v[k] == v) return 3 * t + k;
      }
      return -1;
    };
    for (const auto& [h0, h1, lo, hi] : pairs) {
      const int t0 = h0 / 3, t1 = h1 / 3;
      for (const int v : {lo, hi}) {
        const int c0 = corner(t0, v), c1 = corner(t1, v);
        if (c0 >= 0 && c1 >= 0) dsu.unite(c0, c1);
      }
    }
    std::vector<std::vector<int>> roots(np);
    for (int c = 0; c < 3 * nt; ++c) {
      const int v = good[c / 3].v[c % 3];
      roots[v].push_back(dsu.find(c));
    }
    FindingBuilder nmVertex(opt.splitNonManifoldVertices ? "split_non_manifold_vertices" : "non_manifold_vertex",
                            opt.splitNonManifoldVertices ? Severity::Warning : Severity::Error, lim);
    std::vector<std::pair<int, int>> extraFans;  // (vertex, fan root) of each fan after the first
    for (int v = 0; v < np; ++v) {
      auto& r = roots[v];
      std::sort(r.begin(), r.end());
      r.erase(std::unique(r.begin(), r.end()), r.end());
      const auto n = r.size();
      if (n > 1) {
        nmVertex.add(v, "vertex " + std::to_string(v) + " joins " + std::to_string(n) + " separate fans of faces");
        for (std::size_t k = 1; k < n; ++k) extraFans.emplace_back(v, r[k]);
      }
    }
    if (opt.splitNonManifoldVertices) {
      // Each extra fan's corners move to a new point, a copy of the vertex.
      std::vector<int> copyOfRoot(static_cast<std::size_t>(3 * nt), -1);
      for (const auto& [v, root] : extraFans) {
        copyOfRoot[static_cast<std::size_t>(root)] = static_cast<int>(pointOf.size());
        pointOf.push_back(v);
      }
      for (int c = 0; c < 3 * nt; ++c) {
        const int copy = copyOfRoot[static_cast<std::size_t>(dsu.find(c))];
        if (copy >= 0) good[c / 3].v[c % 3] = copy;
      }
      nmVertex.emit(report, "non-manifold vertices (where separate fans of faces touch) were split",
                    "Each extra fan has its own copy of the vertex; output vertex ids still refer to the input");
    } else {
      nmVertex.emit(report, "non-manifold vertices (where separate fans of faces touch)",
                    "Split these vertices (MeshLab: 'Split Vertices on non Manifold Vertices', or nrg's "
                    "--split-non-manifold where a command offers it)");
    }
  }

  if (!report.ok()) return result;

  // Isolated vertices are dropped; the remaining vertices keep their order.
  const int points = static_cast<int>(pointOf.size());  // input points, then copies of split vertices
  std::vector<int> newId(static_cast<std::size_t>(points), -1);
  for (const Tri& t : good) {
    for (int v : t.v) newId[v] = 0;
  }
  FindingBuilder isolated("isolated_vertices", opt.dropIsolatedVertices ? Severity::Warning : Severity::Error, lim);
  int nv = 0;
  for (int v = 0; v < points; ++v) {
    if (newId[v] == 0) {
      newId[v] = nv++;
      result.inputVertex.push_back(pointOf[static_cast<std::size_t>(v)]);
    } else {
      isolated.add(v);
    }
  }
  isolated.emit(report,
                opt.dropIsolatedVertices ? "isolated vertices (used by no face) were dropped"
                                         : "isolated vertices (used by no face)",
                opt.dropIsolatedVertices ? "Output vertex ids still refer to the input as read" : "Remove them");
  if (!report.ok()) return result;
  if (nt == 0) {
    report.findings.push_back({"no_faces", Severity::Error, "the input has no valid faces", 0, {}});
    return result;
  }

  Positions V(nv, 3);
  for (int v = 0; v < nv; ++v) {
    const auto& p = soup.points[static_cast<std::size_t>(result.inputVertex[v])];
    V.row(v) << p[0], p[1], p[2];
  }
  Faces F(nt, 3);
  result.inputFace.resize(nt);
  for (int t = 0; t < nt; ++t) {
    F.row(t) << newId[good[t].v[0]], newId[good[t].v[1]], newId[good[t].v[2]];
    result.inputFace[t] = good[t].polygon;
  }
  try {
    result.mesh.emplace(std::move(V), std::move(F));
  } catch (const Error& e) {  // a case the checks above missed: still an error, never a crash
    report.findings.push_back({"invalid_topology", Severity::Error, e.what(), 1, {}});
    return result;
  }

  const Components comps = computeComponents(*result.mesh);
  if (comps.count > 1) {
    std::vector<std::int64_t> sizes(comps.count, 0);
    for (int c : comps.faceComponent) ++sizes[c];
    Finding f{"components", Severity::Info, "", comps.count, {}};
    f.message =
        std::to_string(comps.count) + " connected components, kept (faces per component: " +
        idList(std::vector<std::int64_t>(sizes.begin(), sizes.begin() + std::min<int>(comps.count, lim)), comps.count) +
        ")";
    report.findings.push_back(std::move(f));
  }
  return result;
}

}  // namespace nrg
