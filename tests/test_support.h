// Helpers for the nrg test suites: temporary folders and the shared data folder.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace nrg::test {

/// A fresh folder under the system temp dir, removed (with its contents) on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("nrg-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Writes bytes to a file (test set-up only).
inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

/// The shared real-mesh folder (../shared/data), or empty when it is absent.
inline std::string sharedDataDir() {
  const std::filesystem::path p(NRG_DATA_DIR);
  return std::filesystem::is_directory(p) ? p.string() : std::string();
}

}  // namespace nrg::test
