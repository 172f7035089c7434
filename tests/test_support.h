// Helpers for the nrg test suites: temporary folders and the shared data folder.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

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

/// The edges of a rows × cols grid of points (point r · cols + c): each point to its right and
/// upper neighbour, across the last column or row too when that direction wraps around.
inline std::vector<std::pair<int, int>> gridNeighbours(int rows, int cols, bool wrapColumns = false,
                                                       bool wrapRows = false) {
  std::vector<std::pair<int, int>> out;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (c + 1 < cols || wrapColumns) out.emplace_back(r * cols + c, r * cols + (c + 1) % cols);
      if (r + 1 < rows || wrapRows) out.emplace_back(r * cols + c, ((r + 1) % rows) * cols + c);
    }
  }
  return out;
}

/// The shared real-mesh folder (../shared/data), or empty when it is absent.
inline std::string sharedDataDir() {
  const std::filesystem::path p(NRG_DATA_DIR);
  return std::filesystem::is_directory(p) ? p.string() : std::string();
}

}  // namespace nrg::test
