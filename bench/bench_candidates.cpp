// The candidate stage on stanford-dragon-50k with 1,000 farthest-point samples (the issue's
// benchmark: within 5 s on 2 cores, geodesics included), tri and quad, with the curve stage
// alone as the in-process baseline.
#include "nrg/mesh/mesh_io.h"
#include "nrg/patch/candidate_stage.h"
#include "nrg/spectral/hks_samples.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(NRG_DATA_DIR) + "/stanford-dragon-50k.off";
  const int count = argc > 2 ? std::stoi(argv[2]) : 1000;
  if (!std::filesystem::exists(path)) {
    std::printf("skipped: %s not found\n", path.c_str());
    return 0;
  }
  const nrg::LoadedMesh m = nrg::loadMesh(path);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> samples = nrg::farthestPointSamples(m.mesh, count);
  const double fps = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %d vertices, %zu FPS samples in %.2f s (not part of the stage)\n", path.c_str(),
              m.mesh.numVertices(), samples.size(), fps);
  std::printf("%-6s %8s %8s %9s %9s %10s | %8s %8s %8s %8s %8s\n", "pattern", "d_s", "curves", "cycles", "pruned",
              "candidates", "d_s s", "hks s", "curves s", "patch s", "total s");
  for (const auto pattern : {nrg::PatchPattern::Triangle, nrg::PatchPattern::Quad}) {
    nrg::CandidateOptions o;
    o.patterns = {pattern};
    o.hks = false;  // descriptors belong to the spectral stage; timed separately below
    const nrg::CandidateResult r = nrg::computeCandidates(m.mesh, samples, o);
    const auto& s = r.patches.front().stats;
    std::printf("%-6s %8.4f %8zu %9lld %9lld %10lld | %8.2f %8.2f %8.2f %8.2f %8.2f\n",
                pattern == nrg::PatchPattern::Triangle ? "tri" : "quad", r.spacing, r.curves.curves.size(),
                static_cast<long long>(s.cycles), static_cast<long long>(s.prunedByAngle),
                static_cast<long long>(s.candidates), r.timings.spacing, r.timings.descriptors, r.timings.curves,
                r.timings.patches, r.timings.total);
  }
  nrg::CandidateOptions o;
  o.patterns = {nrg::PatchPattern::Triangle, nrg::PatchPattern::Quad};
  const nrg::CandidateResult r = nrg::computeCandidates(m.mesh, samples, o);
  std::printf(
      "both patterns with HKS descriptors (%d eigenpairs): d_s %.2f s, hks %.2f s, curves %.2f s, patches "
      "%.2f s, total %.2f s\n",
      o.eigenpairs, r.timings.spacing, r.timings.descriptors, r.timings.curves, r.timings.patches, r.timings.total);
  return 0;
}
