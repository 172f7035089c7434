// Batch manifests: one nrg job per line of a JSON Lines file (`nrg batch`).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace nrg {

/// One job of a manifest: an nrg subcommand with its inputs and options.
struct BatchJob {
  std::string id;       ///< unique; names the output folder DIR/ID ([A-Za-z0-9][A-Za-z0-9._-]*)
  std::string command;  ///< "detect", "correspond", "samples", "synth", "texels", "eval synthetic", ...
  /// Positional inputs in the command's order (e.g. SOURCE, TARGET), as paths resolved against
  /// the manifest's folder.
  std::vector<std::string> inputs;
  /// Flag name (without the leading dashes) → value. true is a bare flag, false leaves it out,
  /// an array repeats the values after one flag. File-valued options are already resolved.
  nlohmann::json options = nlohmann::json::object();
  /// Every file the job reads (positional and file-valued options): the resume check hashes them.
  std::vector<std::string> inputFiles;
  int line = 0;  ///< 1-based line of the manifest
};

/// A parsed manifest.
struct BatchManifest {
  std::string path;  ///< the manifest file
  std::vector<BatchJob> jobs;
};

/// The subcommands a manifest may name, in a stable order.
[[nodiscard]] std::vector<std::string> batchCommands();

/// Reads a JSON Lines manifest. Each non-blank line not starting with '#' is an object
/// {"id", "command", <positional keys of the command>, "options": {...}}; the positional keys are
/// "mesh" (detect, samples, texels), "source" and "target" (correspond) and "dataset" (eval
/// correspondence). Relative paths are relative to the manifest's folder. Throws IoError when the
/// file cannot be read and InvalidInputError, naming the line, for a malformed line, an unknown
/// command or key, a missing input, a duplicate id, or an "out" option (the batch sets it).
[[nodiscard]] BatchManifest readBatchManifest(const std::string& path);

/// Parses manifest text; `baseDir` resolves relative paths and `name` labels errors.
[[nodiscard]] BatchManifest parseBatchManifest(const std::string& text, const std::string& baseDir,
                                               const std::string& name = "manifest");

/// The job as an nrg command line (without the program name), writing into `outDir` and printing
/// JSON on stdout; `threads` > 0 adds the global --threads flag.
[[nodiscard]] std::vector<std::string> batchJobArguments(const BatchJob& job, const std::string& outDir,
                                                         int threads = 0);

/// 64-bit FNV-1a of a byte string (a change detector, not a cryptographic hash).
[[nodiscard]] std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t seed = 14695981039346656037ULL);

/// The job's key for resuming: a hash of the nrg version, the command, the options and the
/// contents of every input file (`fileHash` gives the hash of one file, so callers can cache).
/// Folders hash the names and contents of the regular files directly inside them.
[[nodiscard]] std::string batchJobKey(const BatchJob& job,
                                      const std::function<std::uint64_t(const std::string&)>& fileHash);

/// The hash of a file's bytes, or of a folder's regular files (names and bytes, sorted by name).
/// Throws IoError when it cannot be read.
[[nodiscard]] std::uint64_t hashInputPath(const std::string& path);

}  // namespace nrg
