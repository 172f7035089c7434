// IntegerProgram assembly and MPS input/output through COIN-OR Clp's reader and writer.
#include "nrg/lp/integer_program.h"

#include "nrg/core/errors.h"
#include "nrg/lp/coin_bridge.h"

#include <unistd.h>

#include <filesystem>
#include <sstream>

namespace nrg {

using coin::fromCoin;
using coin::loadClp;

int IntegerProgram::addColumn(double lower, double upper, double cost, bool isInteger, std::string name) {
  colLower.push_back(lower);
  colUpper.push_back(upper);
  objective.push_back(cost);
  integer.push_back(isInteger ? 1 : 0);
  colNames.push_back(std::move(name));
  return numCols() - 1;
}

int IntegerProgram::addRow(double lower, double upper, const std::vector<std::pair<int, double>>& terms,
                           std::string name) {
  const int r = numRows();
  rowLower.push_back(lower);
  rowUpper.push_back(upper);
  rowNames.push_back(std::move(name));
  for (const auto& [c, v] : terms) {
    entryRow.push_back(r);
    entryCol.push_back(c);
    entryValue.push_back(v);
  }
  return r;
}

void writeMps(const IntegerProgram& p, const std::string& path) {
  const std::filesystem::path target(path);
  if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path())) {
    throw IoError("cannot write " + path + ": the folder " + target.parent_path().string() + " does not exist");
  }
  ClpSimplex model;
  loadClp(model, p);
  for (int c = 0; c < p.numCols(); ++c) {
    if (p.integer[static_cast<std::size_t>(c)]) model.setInteger(c);
  }
  model.copyNames(p.rowNames, p.colNames);
  std::ostringstream tmp;
  tmp << path << ".tmp." << ::getpid() << ".mps";
  const std::string tmpPath = tmp.str();
  if (model.writeMps(tmpPath.c_str(), 0, 1) != 0) {
    std::error_code ec;
    std::filesystem::remove(tmpPath, ec);
    throw IoError("writing the MPS file " + path + " failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmpPath, path, ec);
  if (ec) {
    std::filesystem::remove(tmpPath, ec);
    throw IoError("cannot write " + path + ": " + ec.message());
  }
}

IntegerProgram readMps(const std::string& path) {
  if (!std::filesystem::exists(path)) throw IoError("cannot open " + path);
  ClpSimplex model;
  model.setLogLevel(0);
  if (model.readMps(path.c_str(), true, false) != 0) throw InvalidInputError(path + ": not a readable MPS file");
  IntegerProgram p;
  const int nc = model.numberColumns(), nr = model.numberRows();
  for (int c = 0; c < nc; ++c) {
    p.addColumn(fromCoin(model.columnLower()[c]), fromCoin(model.columnUpper()[c]), model.objective()[c],
                model.isInteger(c), model.columnName(c));
  }
  for (int r = 0; r < nr; ++r) {
    p.rowLower.push_back(fromCoin(model.rowLower()[r]));
    p.rowUpper.push_back(fromCoin(model.rowUpper()[r]));
    p.rowNames.push_back(model.rowName(r));
  }
  const CoinPackedMatrix* m = model.matrix();
  for (int c = 0; c < nc; ++c) {
    const CoinBigIndex start = m->getVectorStarts()[c];
    for (int k = 0; k < m->getVectorLengths()[c]; ++k) {
      p.entryRow.push_back(m->getIndices()[start + k]);
      p.entryCol.push_back(c);
      p.entryValue.push_back(m->getElements()[start + k]);
    }
  }
  return p;
}

}  // namespace nrg
