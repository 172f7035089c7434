// Exact geodesics: nrg against CGAL's Surface_mesh_shortest_path in the same process, and the
// bounded runs the pipeline makes (D = 3 d_s on stanford-dragon-50k with ~1,700 even samples).
// Prints times and ratios; ratios are what to compare across machines.
#include "cgal_geodesic_oracle.h"
#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace {

double seconds(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Euclidean farthest-point sampling of vertices (for spreading benchmark sources evenly).
std::vector<int> farthestPoints(const nrg::Mesh& m, int count) {
  std::vector<double> d(static_cast<std::size_t>(m.numVertices()), std::numeric_limits<double>::infinity());
  std::vector<int> out{0};
  while (static_cast<int>(out.size()) < count) {
    const Eigen::Vector3d p = m.position(out.back());
    int best = 0;
    for (int v = 0; v < m.numVertices(); ++v) {
      d[static_cast<std::size_t>(v)] = std::min(d[static_cast<std::size_t>(v)], (m.position(v) - p).norm());
      if (d[static_cast<std::size_t>(v)] > d[static_cast<std::size_t>(best)]) best = v;
    }
    out.push_back(best);
  }
  return out;
}

void wholeMesh(const char* name, const nrg::Mesh& m, int source) {
  nrg::GeodesicPropagator g(m);
  double ours = std::numeric_limits<double>::infinity();
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    g.propagate(source);
    ours = std::min(ours, seconds(t0));
  }
  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::VectorXd cgal = nrg::test::cgalGeodesicDistances(m, source);
  const double tc = seconds(t1);
  const double err = (cgal - g.distances()).cwiseAbs().maxCoeff();
  std::printf("%-34s %7d vertices  nrg %8.3f s  CGAL %8.3f s  ratio %6.1fx  max |diff| %.2e  windows %lld\n", name,
              m.numVertices(), ours, tc, tc / ours, err, static_cast<long long>(g.stats().windowsCreated));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : std::string(NRG_DATA_DIR);
  std::printf("== whole-mesh single-source propagation (nrg: best of 3; CGAL: 1 run)\n");
  wholeMesh("regular torus grid 200x100", nrg::makeTorus(200, 100, 1.0, 0.4), 0);
  const std::string dragon = data + "/stanford-dragon-50k.off";
  if (!std::filesystem::exists(dragon)) {
    std::printf("%s is absent: skipping the dragon benchmarks\n", dragon.c_str());
    return 0;
  }
  const nrg::Mesh m = nrg::loadMesh(dragon).mesh;
  wholeMesh("stanford-dragon-50k", m, 0);

  std::printf("== bounded runs on stanford-dragon-50k\n");
  const std::vector<int> samples = farthestPoints(m, 1700);
  double spacing = 0;
  for (const int s : samples) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const int t : samples) {
      if (t != s) nearest = std::min(nearest, (m.position(s) - m.position(t)).norm());
    }
    spacing += nearest;
  }
  const double ds = spacing / static_cast<double>(samples.size());
  const std::vector<int> sources(samples.begin(), samples.begin() + 1000);
  nrg::GeodesicBatchOptions o;
  o.geodesic.maxDistance = 3 * ds;
  std::vector<double> times;
  nrg::GeodesicPropagator g(m);
  long long windows = 0;
  for (const int s : sources) {
    const auto t0 = std::chrono::steady_clock::now();
    g.propagate(s, o.geodesic);
    times.push_back(seconds(t0));
    windows += g.stats().windowsCreated;
  }
  std::sort(times.begin(), times.end());
  std::printf("d_s %.5f (mean nearest-sample spacing of %zu samples), D = 3 d_s = %.5f\n", ds, samples.size(), 3 * ds);
  std::printf("one thread: median %.2f ms, 90th pct %.2f ms, max %.2f ms per source; %lld windows per source\n",
              1e3 * times[times.size() / 2], 1e3 * times[times.size() * 9 / 10], 1e3 * times.back(),
              windows / static_cast<long long>(sources.size()));
  const auto t0 = std::chrono::steady_clock::now();
  const auto batch = nrg::computeGeodesicBatch(m, sources, o);
  std::printf("batch of %zu sources on all cores: %.2f s\n", batch.size(), seconds(t0));
  return 0;
}
