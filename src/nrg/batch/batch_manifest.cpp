// Batch manifests (JSON Lines) for `nrg batch`: parsing, validation, the command line of each job,
// and the content keys that make a batch resumable.
#include "nrg/batch/batch_manifest.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace nrg {

namespace {

namespace fs = std::filesystem;

/// How a subcommand takes its inputs and where it writes.
struct CommandSpec {
  std::string name;
  std::vector<std::string> positional;   ///< manifest keys of the positional inputs, in order
  int requiredPositional = 0;            ///< how many of them must be present
  std::vector<std::string> fileOptions;  ///< options whose values are input paths
  std::string outFile;                   ///< empty: --out is a folder; else --out DIR/ID/outFile
  bool json = true;                      ///< the command has --json
};

const std::vector<CommandSpec>& commandSpecs() {
  static const std::vector<CommandSpec> specs = {
      {"detect", {"mesh"}, 0, {"samples"}, "", true},
      {"samples", {"mesh"}, 1, {}, "samples.txt", true},
      {"candidates", {"mesh"}, 1, {"samples"}, "candidates.json", false},
      {"correspond", {"source", "target"}, 2, {}, "", true},
      {"texels", {"mesh"}, 0, {"structure"}, "", true},
      {"synth", {}, 0, {}, "", true},
      {"eval synthetic", {}, 0, {"merge"}, "", true},
      {"eval correspondence", {"dataset"}, 1, {"peers", "merge"}, "", true},
  };
  return specs;
}

const CommandSpec* findSpec(const std::string& name) {
  for (const auto& s : commandSpecs())
    if (s.name == name) return &s;
  return nullptr;
}

/// An absolute path (so that keys do not depend on the folder nrg batch runs from).
std::string resolve(const std::string& path, const std::string& baseDir) {
  const fs::path p(path);
  const fs::path joined = p.is_absolute() || baseDir.empty() ? p : fs::path(baseDir) / p;
  return fs::absolute(joined).lexically_normal().string();
}

/// [A-Za-z0-9][A-Za-z0-9._-]*: a safe folder name.
bool isJobId(const std::string& id) {
  auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); };
  if (id.empty() || !alnum(id[0])) return false;
  return std::all_of(id.begin(), id.end(), [&](char c) { return alnum(c) || c == '.' || c == '_' || c == '-'; });
}

/// [a-z][a-z0-9-]*: a long flag name without its dashes.
bool isFlagName(const std::string& key) {
  if (key.empty() || key[0] < 'a' || key[0] > 'z') return false;
  return std::all_of(key.begin(), key.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'; });
}

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw InvalidInputError(name + ":" + std::to_string(line) + ": " + what);
}

std::string scalarArgument(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

std::vector<std::string> batchCommands() {
  std::vector<std::string> names;
  for (const auto& s : commandSpecs()) names.push_back(s.name);
  return names;
}

BatchManifest parseBatchManifest(const std::string& text, const std::string& baseDir, const std::string& name) {
  static const std::set<std::string> reservedOptions = {"out",     "json", "threads", "quiet",
                                                        "verbose", "help", "version"};
  // Options that write outside the job's folder, where parallel jobs would overwrite each other.
  static const std::set<std::string> writingOptions = {"export-lp", "manifest"};
  BatchManifest manifest;
  manifest.path = name;
  std::set<std::string> ids;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const auto first = raw.find_first_not_of(" \t\r");
    if (first == std::string::npos || raw[first] == '#') continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(raw);
    } catch (const nlohmann::json::parse_error& e) {
      fail(name, line, std::string("not a JSON object: ") + e.what());
    }
    if (!j.is_object()) fail(name, line, "not a JSON object");
    BatchJob job;
    job.line = line;
    if (!j.contains("id") || !j["id"].is_string()) fail(name, line, "needs a string \"id\"");
    job.id = j["id"].get<std::string>();
    if (!isJobId(job.id) || job.id.size() > 200)
      fail(name, line, "id \"" + job.id + "\" must match [A-Za-z0-9][A-Za-z0-9._-]* (it names a folder)");
    if (job.id == "summary.json") fail(name, line, "id \"summary.json\" would collide with the batch's summary");
    if (!ids.insert(job.id).second) fail(name, line, "duplicate id \"" + job.id + "\"");
    if (!j.contains("command") || !j["command"].is_string()) fail(name, line, "needs a string \"command\"");
    job.command = j["command"].get<std::string>();
    const CommandSpec* spec = findSpec(job.command);
    if (spec == nullptr) {
      std::string known;
      for (const auto& c : batchCommands()) known += (known.empty() ? "" : ", ") + c;
      fail(name, line, "unknown command \"" + job.command + "\" (known: " + known + ")");
    }
    for (const auto& [key, value] : j.items()) {
      if (key == "id" || key == "command" || key == "options") continue;
      if (std::find(spec->positional.begin(), spec->positional.end(), key) == spec->positional.end())
        fail(name, line, "unknown key \"" + key + "\" for " + job.command);
    }
    for (std::size_t k = 0; k < spec->positional.size(); ++k) {
      const std::string& key = spec->positional[k];
      if (!j.contains(key)) {
        if (static_cast<int>(k) < spec->requiredPositional) fail(name, line, job.command + " needs \"" + key + "\"");
        break;  // later positionals cannot follow a missing one
      }
      if (!j[key].is_string() || j[key].get<std::string>().empty())
        fail(name, line, "\"" + key + "\" must be a non-empty path");
      job.inputs.push_back(resolve(j[key].get<std::string>(), baseDir));
      job.inputFiles.push_back(job.inputs.back());
    }
    if (j.contains("options")) {
      if (!j["options"].is_object()) fail(name, line, "\"options\" must be an object");
      for (const auto& [key, value] : j["options"].items()) {
        if (!isFlagName(key)) fail(name, line, "option \"" + key + "\" must be a flag name like \"max-iterations\"");
        if (reservedOptions.count(key) != 0) fail(name, line, "option \"" + key + "\" is set by the batch");
        if (writingOptions.count(key) != 0)
          fail(name, line, "option \"" + key + "\" writes outside the job's folder; run that command on its own");
        const bool scalar = value.is_string() || value.is_number() || value.is_boolean();
        bool list = value.is_array() && !value.empty();
        if (list)
          for (const auto& v : value) list = list && (v.is_string() || v.is_number());
        if (!scalar && !list)
          fail(name, line, "option \"" + key + "\" must be a string, number, boolean or non-empty list of them");
        nlohmann::json stored = value;
        if (std::find(spec->fileOptions.begin(), spec->fileOptions.end(), key) != spec->fileOptions.end()) {
          if (!value.is_string()) fail(name, line, "option \"" + key + "\" must be a path");
          stored = resolve(value.get<std::string>(), baseDir);
          job.inputFiles.push_back(stored.get<std::string>());
        }
        job.options[key] = stored;
      }
    }
    manifest.jobs.push_back(std::move(job));
  }
  return manifest;
}

BatchManifest readBatchManifest(const std::string& path) {
  const std::string text = readFileBytes(path);
  BatchManifest m = parseBatchManifest(text, fs::path(path).parent_path().string(), path);
  m.path = path;
  return m;
}

std::vector<std::string> batchJobArguments(const BatchJob& job, const std::string& outDir, int threads) {
  const CommandSpec* spec = findSpec(job.command);
  if (spec == nullptr) throw InvalidInputError("unknown batch command \"" + job.command + "\"");
  std::vector<std::string> args;
  if (threads > 0) {
    args.emplace_back("--threads");
    args.push_back(std::to_string(threads));
  }
  std::istringstream words(job.command);
  for (std::string w; words >> w;) args.push_back(w);
  args.insert(args.end(), job.inputs.begin(), job.inputs.end());
  for (const auto& [key, value] : job.options.items()) {
    if (value.is_boolean()) {
      // false is said, not left out: a flag that is on by default (--prune) must be turned off.
      args.push_back(value.get<bool>() ? "--" + key : "--" + key + "=false");
      continue;
    }
    args.push_back("--" + key);
    if (value.is_array()) {
      for (const auto& v : value) args.push_back(scalarArgument(v));
    } else {
      args.push_back(scalarArgument(value));
    }
  }
  args.emplace_back("--out");
  args.push_back(spec->outFile.empty() ? outDir : (fs::path(outDir) / spec->outFile).string());
  if (spec->json) args.emplace_back("--json");
  return args;
}

std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::uint64_t hashInputPath(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path, ec))
      if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
    if (ec) throw IoError("cannot list the folder '" + path + "': " + ec.message());
    std::sort(names.begin(), names.end());
    std::uint64_t h = fnv1a64("folder");
    for (const auto& n : names) {
      h = fnv1a64(n, h);
      h = fnv1a64(readFileBytes((fs::path(path) / n).string()), h);
    }
    return h;
  }
  return fnv1a64(readFileBytes(path));
}

std::string batchJobKey(const BatchJob& job, const std::function<std::uint64_t(const std::string&)>& fileHash) {
  std::uint64_t h = fnv1a64(std::string("nrg ") + NRG_VERSION);
  h = fnv1a64(job.command, h);
  h = fnv1a64(job.options.dump(), h);  // nlohmann's objects are key-sorted: a canonical form
  for (const auto& f : job.inputFiles) {
    h = fnv1a64(f, h);
    const std::uint64_t fh = fileHash(f);
    h = fnv1a64(std::string(reinterpret_cast<const char*>(&fh), sizeof fh), h);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace nrg
