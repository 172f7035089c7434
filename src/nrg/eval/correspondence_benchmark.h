// The correspondence benchmark (Huang, Guibas & Mitra 2014, Sec. 5 and Table I) with the protocol
// of the blended-intrinsic-maps benchmark (Kim, Lipman & Funkhouser 2011): farthest-point samples
// on the source, the geodesic distance on the target from each sample's image to its true partner,
// divided by sqrt(target area).
#pragma once

#include "nrg/correspond/shape_correspondence.h"
#include "nrg/mesh/mesh_io.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace nrg {

/// Options of scoreCorrespondence() and runCorrespondenceBenchmark().
struct CorrespondenceBenchmarkOptions {
  int samples = 1024;       ///< farthest-point samples on the source (the protocol's 1,024)
  double threshold = 0.25;  ///< error bound of the "fraction under" measure (relative to sqrt(area))
  CorrespondenceOptions correspondence;
  bool splitNonManifoldVertices = true;  ///< load meshes with non-manifold vertices (SCAPE has one)
  int maxPairs = 0;                      ///< run the first this-many pairs only; 0 runs all
  /// Run only this pair ("source", "target" names of pairs.txt); empty runs every pair.
  std::vector<std::string> onlyPair;
  /// Called before each pair with its index, the number of pairs, and "source target".
  std::function<void(int, int, const std::string&)> progress;
};

/// The scores of one pair. Ground truth: vertex i of the source file is vertex i of the target
/// file.
struct PairScore {
  std::string source, target;
  int samples = 0;                  ///< evaluated samples
  int mapped = 0;                   ///< of those, inside the extracted structure
  double meanError = 0;             ///< mean error of the samples in the structure (relative to sqrt(area))
  double fractionUnder = 0;         ///< samples in the structure with error below the threshold, over all samples
  double areaInCorrespondence = 0;  ///< p_m: fraction of the source area the structure covers
  double eGeo = 0;  ///< mean geodesic error of the samples in the structure, % of the target's bbox diagonal
  /// Of the samples, those outside the structure that the map's extension placed (extendMap()).
  int extended = 0;
  double extendedMeanError = 0;      ///< mean error of the samples mapped by the structure or the extension
  double extendedFractionUnder = 0;  ///< samples mapped by either with error below the threshold, over all samples
  double extendedEGeo = 0;           ///< e_geo of the samples mapped by either
  double seconds = 0;                ///< the correspondence's wall time
  std::vector<int> sampleVertices;   ///< source vertex of each sample (file ids)
  std::vector<int> mappedVertices;   ///< its image's nearest target vertex (file ids; structure or extension), or −1
  std::vector<double> errors;        ///< per sample (structure or extension), or NaN when not mapped
  std::vector<char> inStructure;     ///< per sample: its image lies in the structure (else extended, or none)
  std::string error;                 ///< non-empty when the pair failed (its scores are then zero)
};

/// Scores a computed correspondence between two loaded meshes (same vertex ids are partners).
/// Throws InvalidInputError when the files have different vertex counts.
[[nodiscard]] PairScore scoreCorrespondence(const LoadedMesh& source, const LoadedMesh& target,
                                            const CorrespondenceResult& result,
                                            const CorrespondenceBenchmarkOptions& options = {});

/// Runs every pair of DIR/pairs.txt (lines "source target", names of DIR/name.off) and scores it.
/// Throws IoError when pairs.txt or a mesh it names cannot be read (checked before any pair runs)
/// and InvalidInputError for a malformed line; a pair that fails otherwise records its error and
/// the run goes on.
[[nodiscard]] std::vector<PairScore> runCorrespondenceBenchmark(const std::string& dir,
                                                                const CorrespondenceBenchmarkOptions& options = {});

/// The pairs of DIR/pairs.txt (lines "source target"). Throws IoError when it cannot be read and
/// InvalidInputError for a malformed line.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> readBenchmarkPairs(const std::string& dir);

/// The benchmark as an `nrg batch` manifest (JSON Lines): one `eval correspondence` job per pair
/// of DIR/pairs.txt (the first maxPairs when set) with the options' sample counts and rounds.
/// `dir` is written as given, so pass the path the batch will see.
[[nodiscard]] std::string correspondenceBenchmarkManifest(const std::string& dir,
                                                          const CorrespondenceBenchmarkOptions& options);

/// The settings a benchmark's scores depend on, as scores.json records them: `eval_samples`,
/// `threshold`, and `correspondence` (correspondenceParameters() without the mesh names).
[[nodiscard]] nlohmann::json correspondenceBenchmarkSettings(const CorrespondenceBenchmarkOptions& options);

/// The first setting (a path such as "correspondence/samples") whose value differs between two
/// settings objects of correspondenceBenchmarkSettings(), with both values; empty when they agree.
/// A setting only one of them has differs too.
[[nodiscard]] std::string settingsDifference(const nlohmann::json& a, const nlohmann::json& b);

/// A pair's scores as JSON (NaN as null), and back. The back conversion throws InvalidInputError
/// on a malformed object.
[[nodiscard]] nlohmann::json pairScoreToJson(const PairScore& score);
[[nodiscard]] PairScore pairScoreFromJson(const nlohmann::json& j);

/// A published result of a peer method on one pair (peer_results.csv).
struct PeerResult {
  std::string dataset, source, target, method;
  double meanError = 0, fractionUnder = 0;
  int samples = 0;
};

/// Reads peer_results.csv (header dataset,source,target,method,mean_error,frac_under_0.25,samples).
/// Throws IoError or InvalidInputError.
[[nodiscard]] std::vector<PeerResult> readPeerResults(const std::string& path);

/// Writes DIR/pairs/<source>-<target>.csv (sample, source_vertex, mapped_vertex, error,
/// in_structure), DIR/summary.csv (one row per pair and method: ours as "nrg", the structure alone,
/// and "nrg_extended", with the extension, and the peers' on the same pairs) and DIR/summary.md
/// (means per method over the pairs every method has). Throws IoError.
void writeCorrespondenceBenchmark(const std::string& dir, const std::string& dataset,
                                  const std::vector<PairScore>& scores, const std::vector<PeerResult>& peers);

/// The summary table of writeCorrespondenceBenchmark() as Markdown.
[[nodiscard]] std::string correspondenceSummaryTable(const std::string& dataset, const std::vector<PairScore>& scores,
                                                     const std::vector<PeerResult>& peers);

}  // namespace nrg
