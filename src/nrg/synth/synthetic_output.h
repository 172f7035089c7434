// The files of `nrg synth`: the surface, its samples and its ground truth.
#pragma once

#include "nrg/synth/synthetic_pattern.h"

#include <nlohmann/json.hpp>

#include <string>

namespace nrg {

/// truth.json: {"location_points": [vertex ids], "patches": [[corner vertex ids]], "spacing": s,
/// "pattern": "tri"|"quad"} (keys other tools rely on), plus "genus", "extra_points", "vertices",
/// "faces" and "options".
[[nodiscard]] nlohmann::json syntheticTruthJson(const SyntheticPattern& pattern,
                                                const SyntheticPatternOptions& options);

/// Writes DIR/mesh.obj, DIR/samples.txt (every element's vertex, true and extra, shuffled; the
/// format `nrg detect --samples` reads) and DIR/truth.json, each atomically; creates DIR.
/// Throws IoError when a file cannot be written.
void writeSyntheticPattern(const std::string& dir, const SyntheticPattern& pattern,
                           const SyntheticPatternOptions& options);

}  // namespace nrg
