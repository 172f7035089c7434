// The correspondence benchmark of Huang, Guibas & Mitra 2014 (Sec. 5, Table I), scored with the
// protocol of Kim, Lipman & Funkhouser 2011 (blended intrinsic maps): geodesic error on the target
// over farthest-point samples of the source, relative to sqrt(area).
#include "nrg/eval/correspondence_benchmark.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/correspond/correspondence_output.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/mesh/geometry.h"
#include "nrg/spectral/hks_samples.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace nrg {

PairScore scoreCorrespondence(const LoadedMesh& s, const LoadedMesh& t, const CorrespondenceResult& r,
                              const CorrespondenceBenchmarkOptions& o) {
  if (s.inputVertexCount != t.inputVertexCount) {
    throw InvalidInputError("correspondence benchmark: the files have " + std::to_string(s.inputVertexCount) + " and " +
                            std::to_string(t.inputVertexCount) + " vertices, so vertex ids cannot be the ground truth");
  }
  if (o.samples < 1 || !(o.threshold > 0))
    throw InvalidInputError("correspondence benchmark: need samples ≥ 1, threshold > 0");
  PairScore p;
  const int count = std::min(o.samples, s.mesh.numVertices());
  const std::vector<int> samples = farthestPointSamples(s.mesh, count, {0});
  std::vector<int> targetOf(static_cast<std::size_t>(t.inputVertexCount), -1);  // file id → target mesh vertex
  for (int v = static_cast<int>(t.inputVertex.size()) - 1; v >= 0; --v) {
    targetOf[static_cast<std::size_t>(t.inputVertex[static_cast<std::size_t>(v)])] = v;
  }
  const double scale = std::sqrt(totalArea(t.mesh));
  const Eigen::Vector3d lo = t.mesh.V().colwise().minCoeff().transpose(),
                        hi = t.mesh.V().colwise().maxCoeff().transpose();
  const double diagonal = (hi - lo).norm();

  // The true partners of the mapped samples, and one propagation from each.
  std::vector<int> truths, which;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int v = samples[i];
    const int truth = targetOf[static_cast<std::size_t>(s.inputVertex[static_cast<std::size_t>(v)])];
    const MappedPoint& m = r.map[static_cast<std::size_t>(v)];
    if (truth >= 0 && (m.covered || m.extended)) {
      truths.push_back(truth);
      which.push_back(static_cast<int>(i));
    }
  }
  p.errors.assign(samples.size(), std::numeric_limits<double>::quiet_NaN());
  // Most errors are small: the first propagations run to half the threshold, and only the samples
  // they leave unreached run again, to twice the threshold and then without a bound (a bounded
  // run's cost grows with the area it covers, about as the bound squared).
  GeodesicBatchOptions go;
  go.threads = o.correspondence.threads;
  const double bounds[3] = {0.5 * o.threshold * scale, 2 * o.threshold * scale,
                            std::numeric_limits<double>::infinity()};
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<int> sources;
    std::vector<std::size_t> index;
    for (std::size_t k = 0; k < truths.size(); ++k) {
      if (pass == 0 || std::isinf(p.errors[static_cast<std::size_t>(which[k])])) {
        sources.push_back(truths[k]);
        index.push_back(k);
      }
    }
    if (sources.empty()) break;
    go.geodesic.maxDistance = bounds[pass];
    runGeodesicBatch(t.mesh, sources, go, [&](std::size_t i, const GeodesicPropagator& g) {
      const std::size_t k = index[i];
      const int v = samples[static_cast<std::size_t>(which[k])];
      p.errors[static_cast<std::size_t>(which[k])] = g.distance(r.map[static_cast<std::size_t>(v)].point) / scale;
    });
  }
  p.samples = static_cast<int>(samples.size());
  double sum = 0, sumAll = 0;
  int under = 0, underAll = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int v = samples[i];
    p.sampleVertices.push_back(s.inputVertex[static_cast<std::size_t>(v)]);
    const MappedPoint& m = r.map[static_cast<std::size_t>(v)];
    const bool imaged = (m.covered || m.extended) && m.vertex >= 0;
    p.mappedVertices.push_back(imaged ? t.inputVertex[static_cast<std::size_t>(m.vertex)] : -1);
    p.inStructure.push_back(m.covered ? 1 : 0);
    if (std::isnan(p.errors[i])) continue;
    const bool below = p.errors[i] < o.threshold;
    sumAll += p.errors[i];
    underAll += below ? 1 : 0;
    if (!m.covered) {
      ++p.extended;
      continue;
    }
    ++p.mapped;
    sum += p.errors[i];
    under += below ? 1 : 0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int all = p.mapped + p.extended;
  p.meanError = p.mapped > 0 ? sum / p.mapped : nan;
  p.fractionUnder = p.samples > 0 ? static_cast<double>(under) / p.samples : 0;
  p.extendedMeanError = all > 0 ? sumAll / all : nan;
  p.extendedFractionUnder = p.samples > 0 ? static_cast<double>(underAll) / p.samples : 0;
  p.areaInCorrespondence = r.sourceCoverage;
  p.eGeo = p.mapped > 0 ? 100 * p.meanError * scale / diagonal : nan;
  p.extendedEGeo = all > 0 ? 100 * p.extendedMeanError * scale / diagonal : nan;
  p.seconds = r.timings.count("total") ? r.timings.at("total") : 0;
  return p;
}

std::vector<std::pair<std::string, std::string>> readBenchmarkPairs(const std::string& dir) {
  const std::filesystem::path d(dir);
  std::ifstream in(d / "pairs.txt");
  if (!in) throw IoError((d / "pairs.txt").string() + ": cannot read the list of pairs");
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    std::string a, b, extra;
    if (!(ls >> a)) continue;  // blank line
    if (!(ls >> b) || (ls >> extra)) {
      throw InvalidInputError((d / "pairs.txt").string() + ":" + std::to_string(n) + ": expected \"source target\"");
    }
    pairs.emplace_back(a, b);
  }
  return pairs;
}

std::string correspondenceBenchmarkManifest(const std::string& dir, const CorrespondenceBenchmarkOptions& o) {
  std::vector<std::pair<std::string, std::string>> pairs = readBenchmarkPairs(dir);
  if (o.maxPairs > 0 && static_cast<int>(pairs.size()) > o.maxPairs) pairs.resize(static_cast<std::size_t>(o.maxPairs));
  std::string out;
  for (const auto& [a, b] : pairs) {
    nlohmann::json job = {{"id", a + "-" + b},
                          {"command", "eval correspondence"},
                          {"dataset", dir},
                          {"options",
                           {{"pair", {a, b}},
                            {"eval-samples", o.samples},
                            {"samples", o.correspondence.samples},
                            {"iterations", o.correspondence.iterations},
                            {"consensus", o.correspondence.consensusRadius},
                            {"cell-spacing", o.correspondence.hyper.cellSpacing},
                            {"rounding-batch", o.correspondence.solve.roundingBatch},
                            // A false boolean runs as --prune=false (see batch_manifest.cpp).
                            {"prune", o.correspondence.pruneInconsistent},
                            {"component-consensus", o.correspondence.componentConsensus},
                            {"consensus-loosen", o.correspondence.consensusLoosenFactor},
                            {"multilaterate-structure", o.correspondence.extension.placeCovered},
                            {"sub-vertex", o.correspondence.extension.subVertex},
                            {"extension-radius", o.correspondence.extension.radius}}}};
    out += job.dump() + "\n";
  }
  return out;
}

nlohmann::json correspondenceBenchmarkSettings(const CorrespondenceBenchmarkOptions& o) {
  nlohmann::json c = correspondenceParameters(o.correspondence, "", "");
  c.erase("source");
  c.erase("target");
  return {{"eval_samples", o.samples}, {"threshold", o.threshold}, {"correspondence", c}};
}

namespace {

std::string differenceAt(const std::string& path, const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const std::string& k : keys) {
      const std::string at = path.empty() ? k : path + "/" + k;
      if (!a.contains(k) || !b.contains(k)) {
        return at + " (" + (a.contains(k) ? a[k].dump() : "absent") + " against " +
               (b.contains(k) ? b[k].dump() : "absent") + ")";
      }
      if (std::string d = differenceAt(at, a[k], b[k]); !d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (path.empty() ? "the settings" : path) + " (" + a.dump() + " against " + b.dump() + ")";
}

}  // namespace

std::string settingsDifference(const nlohmann::json& a, const nlohmann::json& b) {
  return differenceAt("", a, b);
}

namespace {
nlohmann::json numberOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}
double numberOrNan(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}
}  // namespace

nlohmann::json pairScoreToJson(const PairScore& p) {
  nlohmann::json errors = nlohmann::json::array();
  for (const double e : p.errors) errors.push_back(numberOrNull(e));
  std::vector<int> inStructure(p.inStructure.begin(), p.inStructure.end());
  return {{"source", p.source},
          {"target", p.target},
          {"samples", p.samples},
          {"mapped", p.mapped},
          {"mean_error", numberOrNull(p.meanError)},
          {"frac_under", p.fractionUnder},
          {"p_m", p.areaInCorrespondence},
          {"e_geo", numberOrNull(p.eGeo)},
          {"extended", p.extended},
          {"extended_mean_error", numberOrNull(p.extendedMeanError)},
          {"extended_frac_under", p.extendedFractionUnder},
          {"extended_e_geo", numberOrNull(p.extendedEGeo)},
          {"seconds", p.seconds},
          {"sample_vertices", p.sampleVertices},
          {"mapped_vertices", p.mappedVertices},
          {"errors", errors},
          {"in_structure", inStructure},
          {"error", p.error}};
}

PairScore pairScoreFromJson(const nlohmann::json& j) {
  try {
    PairScore p;
    p.source = j.at("source").get<std::string>();
    p.target = j.at("target").get<std::string>();
    p.samples = j.at("samples").get<int>();
    p.mapped = j.at("mapped").get<int>();
    p.meanError = numberOrNan(j.at("mean_error"));
    p.fractionUnder = j.at("frac_under").get<double>();
    p.areaInCorrespondence = j.at("p_m").get<double>();
    p.eGeo = numberOrNan(j.at("e_geo"));
    p.extended = j.at("extended").get<int>();
    p.extendedMeanError = numberOrNan(j.at("extended_mean_error"));
    p.extendedFractionUnder = j.at("extended_frac_under").get<double>();
    p.extendedEGeo = numberOrNan(j.at("extended_e_geo"));
    p.seconds = j.at("seconds").get<double>();
    p.sampleVertices = j.at("sample_vertices").get<std::vector<int>>();
    p.mappedVertices = j.at("mapped_vertices").get<std::vector<int>>();
    for (const auto& e : j.at("errors")) p.errors.push_back(numberOrNan(e));
    for (const int b : j.at("in_structure").get<std::vector<int>>()) p.inStructure.push_back(b != 0 ? 1 : 0);
    p.error = j.at("error").get<std::string>();
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(std::string("malformed pair scores: ") + e.what());
  }
}

std::vector<PairScore> runCorrespondenceBenchmark(const std::string& dir, const CorrespondenceBenchmarkOptions& o) {
  const std::filesystem::path d(dir);
  std::vector<std::pair<std::string, std::string>> pairs = readBenchmarkPairs(dir);
  if (o.maxPairs > 0 && static_cast<int>(pairs.size()) > o.maxPairs) pairs.resize(static_cast<std::size_t>(o.maxPairs));
  if (!o.onlyPair.empty()) {
    if (o.onlyPair.size() != 2) throw InvalidInputError("the pair to run needs a source and a target name");
    const std::pair<std::string, std::string> want(o.onlyPair[0], o.onlyPair[1]);
    if (std::find(pairs.begin(), pairs.end(), want) == pairs.end())
      throw InvalidInputError((d / "pairs.txt").string() + " has no pair \"" + want.first + " " + want.second + "\"");
    pairs = {want};
  }
  for (const auto& [a, b] : pairs) {  // a missing mesh is bad input, found before any pair runs
    for (const std::string& name : {a, b}) {
      if (!std::filesystem::is_regular_file(d / (name + ".off"))) {
        throw IoError((d / (name + ".off")).string() + ": no such mesh (named in pairs.txt)");
      }
    }
  }
  MeshBuildOptions mo;
  mo.splitNonManifoldVertices = o.splitNonManifoldVertices;
  std::vector<PairScore> scores;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& [a, b] = pairs[i];
    if (o.progress) o.progress(static_cast<int>(i), static_cast<int>(pairs.size()), a + " " + b);
    PairScore p;
    try {
      const LoadedMesh ma = loadMesh((d / (a + ".off")).string(), mo);
      const LoadedMesh mb = loadMesh((d / (b + ".off")).string(), mo);
      const CorrespondenceResult r = computeShapeCorrespondence(ma.mesh, mb.mesh, o.correspondence);
      p = scoreCorrespondence(ma, mb, r, o);
    } catch (const std::exception& e) {
      p = PairScore{};
      p.error = e.what();
    }
    p.source = a;
    p.target = b;
    scores.push_back(std::move(p));
  }
  return scores;
}

std::vector<PeerResult> readPeerResults(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot read the peers' results");
  std::string line;
  if (!std::getline(in, line) || line.rfind("dataset,source,target,method,mean_error,frac_under_0.25", 0) != 0) {
    throw InvalidInputError(path +
                            ": expected the header dataset,source,target,method,mean_error,frac_under_0.25,samples");
  }
  std::vector<PeerResult> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    if (f.size() < 7) throw InvalidInputError(path + ":" + std::to_string(n) + ": expected 7 fields");
    PeerResult p{f[0], f[1], f[2], f[3], 0, 0, 0};
    try {
      p.meanError = std::stod(f[4]);
      p.fractionUnder = std::stod(f[5]);
      p.samples = std::stoi(f[6]);
    } catch (const std::exception&) {
      throw InvalidInputError(path + ":" + std::to_string(n) + ": a number does not parse");
    }
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

std::string number(double x, const char* format = "%.4f") {
  if (std::isnan(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

}  // namespace

std::string correspondenceSummaryTable(const std::string& dataset, const std::vector<PairScore>& scores,
                                       const std::vector<PeerResult>& peers) {
  // Means over the pairs every method has a result on (ours: the pairs that did not fail).
  std::set<std::pair<std::string, std::string>> ours;
  for (const PairScore& p : scores) {
    if (p.error.empty()) ours.emplace(p.source, p.target);
  }
  std::map<std::string, std::vector<const PeerResult*>> byMethod;
  for (const PeerResult& r : peers) {
    if (r.dataset == dataset && ours.count({r.source, r.target})) byMethod[r.method].push_back(&r);
  }
  std::ostringstream t;
  t << "| method (" << dataset << ", " << ours.size() << " of " << scores.size()
    << " pairs) | mean error | fraction under 0.25 | mapped | p_m | e_geo (%) | seconds per pair |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const bool extended : {false, true}) {
    double e = 0, f = 0, m = 0, pm = 0, g = 0, sec = 0;
    int n = 0;
    for (const PairScore& p : scores) {
      if (!p.error.empty()) continue;
      ++n;
      const double pe = extended ? p.extendedMeanError : p.meanError, pg = extended ? p.extendedEGeo : p.eGeo;
      e += std::isnan(pe) ? 0 : pe;
      f += extended ? p.extendedFractionUnder : p.fractionUnder;
      m += p.samples > 0 ? static_cast<double>(p.mapped + (extended ? p.extended : 0)) / p.samples : 0;
      pm += p.areaInCorrespondence;
      g += std::isnan(pg) ? 0 : pg;
      sec += p.seconds;
    }
    if (n > 0) {
      t << (extended ? "| nrg (hyper-patches, extended map) | " : "| nrg (hyper-patches) | ") << number(e / n) << " | "
        << number(f / n, "%.3f") << " | " << number(m / n, "%.3f") << " | " << number(pm / n, "%.3f") << " | "
        << number(g / n, "%.2f") << " | " << number(sec / n, "%.1f") << " |\n";
    }
  }
  for (const auto& [method, rows] : byMethod) {
    double me = 0, mf = 0;
    for (const PeerResult* r : rows) {
      me += r->meanError;
      mf += r->fractionUnder;
    }
    const auto k = static_cast<double>(rows.size());
    t << "| " << method << " (" << rows.size() << " pairs) | " << number(me / k) << " | " << number(mf / k, "%.3f")
      << " | 1.000 | | | |\n";
  }
  return t.str();
}

void writeCorrespondenceBenchmark(const std::string& dir, const std::string& dataset,
                                  const std::vector<PairScore>& scores, const std::vector<PeerResult>& peers) {
  const std::filesystem::path d(dir);
  createOutputFolder((d / "pairs").string());
  std::ostringstream summary;
  summary << "dataset,source,target,method,mean_error,frac_under_0.25,samples,mapped,p_m,e_geo,seconds,error\n";
  for (const PairScore& p : scores) {
    std::ostringstream csv;
    csv << "sample,source_vertex,mapped_vertex,error,in_structure\n";
    for (std::size_t i = 0; i < p.sampleVertices.size(); ++i) {
      csv << i << ',' << p.sampleVertices[i] << ',' << p.mappedVertices[i] << ',' << number(p.errors[i], "%.6g") << ','
          << (i < p.inStructure.size() && p.inStructure[i] ? 1 : 0) << '\n';
    }
    writeTextFileAtomically((d / "pairs" / (p.source + "-" + p.target + ".csv")).string(), csv.str());
    std::string err = p.error;
    for (char& c : err) {
      if (c == ',' || c == '\n') c = ';';
    }
    summary << dataset << ',' << p.source << ',' << p.target << ",nrg," << number(p.meanError, "%.5f") << ','
            << number(p.fractionUnder) << ',' << p.samples << ',' << p.mapped << ',' << number(p.areaInCorrespondence)
            << ',' << number(p.eGeo, "%.3f") << ',' << number(p.seconds, "%.2f") << ',' << err << '\n';
    summary << dataset << ',' << p.source << ',' << p.target << ",nrg_extended," << number(p.extendedMeanError, "%.5f")
            << ',' << number(p.extendedFractionUnder) << ',' << p.samples << ',' << p.mapped + p.extended << ','
            << number(p.areaInCorrespondence) << ',' << number(p.extendedEGeo, "%.3f") << ','
            << number(p.seconds, "%.2f") << ',' << err << '\n';
    for (const PeerResult& r : peers) {
      if (r.dataset == dataset && r.source == p.source && r.target == p.target) {
        summary << dataset << ',' << r.source << ',' << r.target << ',' << r.method << ','
                << number(r.meanError, "%.5f") << ',' << number(r.fractionUnder) << ',' << r.samples << ',' << r.samples
                << ",,,,\n";
      }
    }
  }
  writeTextFileAtomically((d / "summary.csv").string(), summary.str());
  writeTextFileAtomically((d / "summary.md").string(), correspondenceSummaryTable(dataset, scores, peers));
}

}  // namespace nrg
