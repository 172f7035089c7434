// A sparse (mixed) integer linear program in column/row-bound form, independent of any solver:
//   min cᵀx  subject to  rowLower ≤ A x ≤ rowUpper,  colLower ≤ x ≤ colUpper.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace nrg {

/// A linear program with optional integrality marks. Infinite bounds are ±infinity.
struct IntegerProgram {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  std::vector<double> colLower, colUpper, objective;
  std::vector<char> integer;  ///< 1 for an integer (binary) column
  std::vector<std::string> colNames;
  std::vector<double> rowLower, rowUpper;
  std::vector<std::string> rowNames;
  // The constraint matrix A as (row, column, value) entries.
  std::vector<int> entryRow, entryCol;
  std::vector<double> entryValue;

  [[nodiscard]] int numCols() const { return static_cast<int>(objective.size()); }
  [[nodiscard]] int numRows() const { return static_cast<int>(rowLower.size()); }
  [[nodiscard]] int numEntries() const { return static_cast<int>(entryValue.size()); }

  /// Adds a column and returns its index.
  int addColumn(double lower, double upper, double cost, bool isInteger, std::string name);
  /// Adds the row lower ≤ Σ value·x[col] ≤ upper and returns its index.
  int addRow(double lower, double upper, const std::vector<std::pair<int, double>>& terms, std::string name);
};

/// Writes the program in (free) MPS format, atomically. Integer columns are marked. Throws IoError.
void writeMps(const IntegerProgram& program, const std::string& path);

/// Reads an MPS file (through Clp's reader). Throws IoError or InvalidInputError.
[[nodiscard]] IntegerProgram readMps(const std::string& path);

}  // namespace nrg
