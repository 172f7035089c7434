// Atomic file output by temp file + rename (POSIX rename(2) is atomic within a file system).
#include "nrg/core/atomic_file.h"

#include "nrg/core/errors.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace nrg {

namespace {

std::string temporaryName(const std::string& path) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  std::ostringstream s;
  s << path << ".tmp." << ::getpid() << '.' << std::hex << rng();
  return s.str();
}

}  // namespace

void requireOutputFolderOf(const std::string& path) {
  const std::filesystem::path target(path);
  if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path())) {
    throw IoError("cannot write " + path + ": the folder " + target.parent_path().string() + " does not exist");
  }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer, bool binary) {
  requireOutputFolderOf(path);
  const std::string tmp = temporaryName(path);
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
      if (!out) throw IoError("cannot write " + path + ": " + std::strerror(errno));
      writer(out);
      out.flush();
      if (!out) throw IoError("writing " + path + " failed: " + std::strerror(errno));
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw IoError("cannot write " + path + ": " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void createOutputFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw IoError("cannot create the folder " + dir +
                  (ec ? " (" + ec.message() + ")" : std::string(": a file is in the way")));
  }
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

std::string readFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read " + path + ": it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError("reading " + path + " failed");
  return std::move(s).str();
}

}  // namespace nrg
