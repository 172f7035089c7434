// Structural checks of OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) contents.
// Format references: the Wavefront OBJ appendix, Princeton's OFF description (Geomview), Greg
// Turk's PLY description, and the 3D Systems STL specification.
#include "nrg/mesh/mesh_file_check.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace nrg {

const char* problemCode(FileProblem problem) {
  switch (problem) {
    case FileProblem::Empty: return "empty_file";
    case FileProblem::Truncated: return "truncated_file";
    case FileProblem::Garbage: return "garbage";
    case FileProblem::NonFiniteCoordinate: return "non_finite_coordinate";
    case FileProblem::IndexOutOfRange: return "index_out_of_range";
  }
  return "unknown";
}

namespace {

FileCheck fail(FileProblem p, std::string message) {
  FileCheck c;
  c.problem = p;
  c.message = std::move(message);
  return c;
}

bool isSpace(char ch) {
  return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == '\v' || ch == '\f';
}

bool isBinaryByte(unsigned char ch) {
  return ch == 0 || (ch < 0x20 && !isSpace(static_cast<char>(ch))) || ch == 0x7f;
}

/// Lines of a text file with whitespace-separated tokens and 1-based line numbers.
struct Line {
  std::size_t number = 0;
  std::vector<std::string_view> tokens;
  bool last = false;           ///< no complete line follows
  bool endsNewline = true;     ///< the line ends with '\n' (false only for the final line)
  bool binary = false;         ///< the line holds control bytes
  bool inlineComment = false;  ///< a '#' after data (the parsers do not accept it)
};

class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  /// Next line, or false at the end of input. With `comments`, a line whose first token starts
  /// with '#' is empty, and a later token starting with '#' sets inlineComment.
  bool next(Line& line, bool comments) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    line.endsNewline = end != std::string_view::npos;
    if (!line.endsNewline) end = text_.size();
    const std::string_view s = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    line.number = ++number_;
    line.last = pos_ >= text_.size();
    line.binary = std::any_of(s.begin(), s.end(), [](char c) { return isBinaryByte(static_cast<unsigned char>(c)); });
    line.inlineComment = false;
    line.tokens.clear();
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && isSpace(s[i])) ++i;
      std::size_t j = i;
      while (j < s.size() && !isSpace(s[j])) ++j;
      if (j > i) line.tokens.push_back(s.substr(i, j - i));
      i = j;
    }
    if (comments && !line.tokens.empty()) {
      if (line.tokens[0].front() == '#') {
        line.tokens.clear();
      } else {
        line.inlineComment = std::any_of(line.tokens.begin(), line.tokens.end(),
                                         [](std::string_view t) { return t.find('#') != std::string_view::npos; });
      }
    }
    return true;
  }

  /// Next line with at least one token (or binary bytes).
  bool nextNonEmpty(Line& line, bool comments) {
    while (next(line, comments)) {
      if (line.binary || !line.tokens.empty()) return true;
    }
    return false;
  }

  /// Byte offset just past the last line returned.
  [[nodiscard]] std::size_t position() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

enum class Num { Ok, NonFinite, Bad };

/// Takes out one leading '+', which std::from_chars does not read; false for "+-", which
/// from_chars would then read as negative ("+-20" as -20) where stream extraction (CGAL) fails.
bool dropPlus(std::string_view& t) {
  if (t.empty() || t.front() != '+') return true;
  t.remove_prefix(1);
  return t.empty() || t.front() != '-';
}

Num parseDouble(std::string_view t, double& out) {
  if (!dropPlus(t) || t.empty()) return Num::Bad;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (ec != std::errc() || p != t.data() + t.size()) {
    // from_chars rejects out-of-range magnitudes. Too large (1e999) is not finite; too small
    // (1e-400) is read as 0 (or a subnormal) by stream extraction, as by strtod.
    if (ec == std::errc::result_out_of_range && p == t.data() + t.size()) {
      const std::string copy(t);
      const double v = std::strtod(copy.c_str(), nullptr);
      if (std::abs(v) < 1) {
        out = v;
        return Num::Ok;
      }
      return Num::NonFinite;
    }
    return Num::Bad;
  }
  return std::isfinite(out) ? Num::Ok : Num::NonFinite;
}

bool parseInt(std::string_view t, std::int64_t& out) {
  if (!dropPlus(t) || t.empty()) return false;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && p == t.data() + t.size();
}

std::string lineRef(const Line& l) {
  return "line " + std::to_string(l.number);
}

std::string quoted(std::string_view t) {
  std::string s(t.substr(0, 40));
  for (char& c : s) {
    if (isBinaryByte(static_cast<unsigned char>(c))) c = '?';
  }
  return "'" + s + (t.size() > 40 ? "...'" : "'");
}

bool allWhitespace(std::string_view bytes) {
  return std::all_of(bytes.begin(), bytes.end(), isSpace);
}

/// Checks the first three tokens of a vertex record.
std::optional<FileCheck> checkCoordinates(const Line& l, std::size_t first, std::int64_t vertex) {
  for (std::size_t k = first; k < first + 3; ++k) {
    double x = 0;
    const Num n = parseDouble(l.tokens[k], x);
    if (n == Num::NonFinite) {
      return fail(FileProblem::NonFiniteCoordinate, lineRef(l) + ": vertex " + std::to_string(vertex) +
                                                        " has the non-finite coordinate " + quoted(l.tokens[k]) +
                                                        "; fix or remove that vertex");
    }
    if (n == Num::Bad) {
      return fail(FileProblem::Garbage, lineRef(l) + ": vertex " + std::to_string(vertex) + " has the coordinate " +
                                            quoted(l.tokens[k]) + ", which is not a number");
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------- OFF

/// CGAL takes three or four colour values as bytes when the first three are whole numbers, and
/// otherwise as fractions that it scales by 255: in both readings each must fit in 0..255.
bool offColourFits(const Line& l, std::size_t first, std::size_t count) {
  if (count < 3) return true;
  double c[3];
  bool whole = true;
  for (std::size_t k = 0; k < 3; ++k) {
    if (parseDouble(l.tokens[first + k], c[k]) != Num::Ok) return false;
    whole = whole && std::floor(c[k]) == c[k];
  }
  const double top = whole ? 255 : 1;
  return std::all_of(c, c + 3, [top](double x) { return x >= 0 && x <= top; });
}

FileCheck checkOff(std::string_view bytes) {
  // CGAL's OFF scanner is token-based and trusts the layout (it sizes per-vertex colour buffers
  // from the header), so this check insists on one record per line with a consistent layout.
  LineReader reader(bytes);
  Line l;
  auto inlineComment = [&]() {
    return fail(FileProblem::Garbage, lineRef(l) + ": comments must be on lines of their own in OFF files");
  };
  if (!reader.nextNonEmpty(l, true)) return fail(FileProblem::Empty, "the file holds only comments");
  if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data where the OFF header should be");
  if (l.inlineComment) return inlineComment();
  const std::string_view magic = l.tokens[0];
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") {
    return fail(FileProblem::Garbage, lineRef(l) + ": expected the OFF header keyword, found " + quoted(magic));
  }
  const std::string_view prefix = magic.substr(0, magic.size() - 3);
  const bool texture = prefix.starts_with("ST");
  std::string_view rest = texture ? prefix.substr(2) : prefix;
  const bool colour = rest.starts_with("C");
  if (colour) rest.remove_prefix(1);
  const bool normal = rest.starts_with("N");
  if (normal) rest.remove_prefix(1);
  if (!rest.empty()) {
    return fail(FileProblem::Garbage, lineRef(l) + ": the OFF variant " + quoted(magic) +
                                          " is not supported; use OFF, COFF, NOFF, CNOFF or STOFF");
  }
  if (l.tokens.size() > 1 && l.tokens[1] == "BINARY") {
    return fail(FileProblem::Garbage, lineRef(l) + ": binary OFF is not supported; convert to ASCII OFF or PLY");
  }
  std::size_t countStart = 1;
  if (l.tokens.size() == 1) {
    if (!reader.nextNonEmpty(l, true)) return fail(FileProblem::Truncated, "the file ends after the OFF keyword");
    if (l.inlineComment) return inlineComment();
    countStart = 0;
  }
  std::int64_t nv = 0, nf = 0, ne = 0;
  if (l.tokens.size() != countStart + 3 || !parseInt(l.tokens[countStart], nv) ||
      !parseInt(l.tokens[countStart + 1], nf) || !parseInt(l.tokens[countStart + 2], ne) || nv < 0 || nf < 0) {
    if (l.last && !l.endsNewline)
      return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside the OFF counts");
    return fail(FileProblem::Garbage, lineRef(l) + ": expected the three OFF counts (vertices, faces, edges)");
  }
  // Each record needs at least 6 bytes ("0 0 0\n", "3 0 1 2\n"): reject impossible counts early.
  const auto remaining = static_cast<std::int64_t>(bytes.size() - reader.position());
  if (nv > remaining / 6 + 1 || nf > remaining / 8 + 1) {
    return fail(FileProblem::Truncated, "the header declares " + std::to_string(nv) + " vertices and " +
                                            std::to_string(nf) + " faces, more than the " + std::to_string(remaining) +
                                            " remaining bytes can hold");
  }
  const std::size_t base = 3 + (normal ? 3 : 0) + (texture ? 2 : 0);
  std::size_t layout = 0;  // the token count of every vertex line, set by the first
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!reader.nextNonEmpty(l, true)) {
      return fail(FileProblem::Truncated, "the header declares " + std::to_string(nv) +
                                              " vertices but the file ends after " + std::to_string(v));
    }
    if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data inside the vertex list");
    if (l.inlineComment) return inlineComment();
    const bool cut = l.last && !l.endsNewline;
    const std::size_t n = l.tokens.size();
    const bool validCount = colour ? (n == base + 3 || n == base + 4 || n == base + 1) : n == base;
    if (!validCount || (layout != 0 && n != layout)) {
      if (cut && n < base + (colour ? 3 : 0)) {
        return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside vertex " + std::to_string(v));
      }
      return fail(FileProblem::Garbage,
                  lineRef(l) + ": vertex " + std::to_string(v) + " has " + std::to_string(n) + " values; a " +
                      std::string(magic) + " vertex line has " +
                      (layout != 0 ? std::to_string(layout)
                                   : std::to_string(base) + (colour ? " plus 1, 3 or 4 colour values" : "")));
    }
    layout = n;
    if (auto bad = checkCoordinates(l, 0, v)) return *bad;
    // Geomview's order (which CGAL follows): coordinates, normal, colour, texture coordinates.
    const std::size_t colourStart = 3 + (normal ? 3 : 0);
    const std::size_t colourEnd = colourStart + (n - base);
    for (std::size_t k = 3; k < n; ++k) {
      double x = 0;
      const bool isColour = k >= colourStart && k < colourEnd;
      if (parseDouble(l.tokens[k], x) != Num::Ok || (isColour && (x < 0 || x > 255))) {
        if (cut && k + 1 == n)
          return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside vertex " + std::to_string(v));
        return fail(FileProblem::Garbage,
                    lineRef(l) + ": vertex " + std::to_string(v) + " has the bad value " + quoted(l.tokens[k]));
      }
    }
    if (colour && !offColourFits(l, colourStart, n - base)) {
      return fail(FileProblem::Garbage,
                  lineRef(l) + ": vertex " + std::to_string(v) +
                      " has a colour that is neither three bytes (0-255) nor three fractions (0-1)");
    }
  }
  // In a COFF file CGAL's scanner reads a colour for every face after the first coloured one, so
  // from that face on each face must carry colour values.
  std::int64_t firstColouredFace = -1;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!reader.nextNonEmpty(l, true)) {
      return fail(FileProblem::Truncated,
                  "the header declares " + std::to_string(nf) + " faces but the file ends after " + std::to_string(f));
    }
    if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data inside the face list");
    if (l.inlineComment) return inlineComment();
    const bool cut = l.last && !l.endsNewline;
    std::int64_t n = 0;
    if (!parseInt(l.tokens[0], n) || n < 0 || n > 100000) {
      return fail(FileProblem::Garbage, lineRef(l) + ": face " + std::to_string(f) +
                                            " should start with its corner count, found " + quoted(l.tokens[0]));
    }
    const auto given = static_cast<std::int64_t>(l.tokens.size()) - 1;
    const std::int64_t extra = given - n;
    if (extra < 0 || extra == 2 || extra > 4) {
      if (cut && extra < 0) {
        return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside face " + std::to_string(f));
      }
      return fail(FileProblem::Garbage, lineRef(l) + ": face " + std::to_string(f) + " declares " + std::to_string(n) +
                                            " corners but the line has " + std::to_string(given) +
                                            " values (corners plus 0, 1, 3 or 4 colour values)");
    }
    if (colour && extra > 0 && firstColouredFace < 0) firstColouredFace = f;
    if (colour && extra == 0 && firstColouredFace >= 0) {
      if (cut) return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside face " + std::to_string(f));
      return fail(FileProblem::Garbage, lineRef(l) + ": face " + std::to_string(f) +
                                            " has no colour values, but face " + std::to_string(firstColouredFace) +
                                            " has; in a " + std::string(magic) +
                                            " file every face after the first coloured one needs colour values");
    }
    for (std::int64_t k = 1; k <= given; ++k) {
      const std::string_view t = l.tokens[static_cast<std::size_t>(k)];
      if (k > n) {
        double x = 0;
        if (parseDouble(t, x) != Num::Ok || x < 0 || x > 255) {
          return fail(FileProblem::Garbage,
                      lineRef(l) + ": face " + std::to_string(f) + " has the bad colour value " + quoted(t));
        }
        if (k == given && colour &&
            !offColourFits(l, static_cast<std::size_t>(n) + 1, static_cast<std::size_t>(extra))) {
          return fail(FileProblem::Garbage,
                      lineRef(l) + ": face " + std::to_string(f) +
                          " has a colour that is neither three bytes (0-255) nor three fractions (0-1)");
        }
        continue;
      }
      std::int64_t id = 0;
      if (!parseInt(t, id)) {
        return fail(FileProblem::Garbage, lineRef(l) + ": face " + std::to_string(f) + " has the vertex id " +
                                              quoted(t) + ", which is not an integer");
      }
      if (id < 0 || id >= nv) {
        return fail(FileProblem::IndexOutOfRange, lineRef(l) + ": face " + std::to_string(f) + " refers to vertex " +
                                                      std::to_string(id) + ", but the file has " + std::to_string(nv) +
                                                      " vertices (0-based ids)");
      }
    }
  }
  FileCheck ok;
  ok.declaredVertices = nv;
  ok.declaredFaces = nf;
  return ok;
}

// ---------------------------------------------------------------------------------------- OBJ

FileCheck checkObj(std::string_view bytes) {
  LineReader reader(bytes);
  Line l;
  std::int64_t nv = 0, nf = 0;
  struct Ref {
    std::size_t line;
    std::int64_t face, id;
  };
  std::vector<Ref> forward;  // positive ids beyond the vertices read so far, checked at the end
  while (reader.next(l, true)) {
    if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data in a text OBJ file");
    if (l.tokens.empty()) continue;
    if (l.inlineComment && (l.tokens[0] == "v" || l.tokens[0] == "f")) {
      return fail(FileProblem::Garbage, lineRef(l) + ": comments must be on lines of their own in OBJ files");
    }
    const std::string_view key = l.tokens[0];
    const bool cut = l.last && !l.endsNewline;
    if (key == "v") {
      if (l.tokens.size() < 4) {
        if (cut)
          return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside vertex " + std::to_string(nv));
        return fail(FileProblem::Garbage, lineRef(l) + ": vertex " + std::to_string(nv) + " has " +
                                              std::to_string(l.tokens.size() - 1) + " coordinates instead of 3");
      }
      if (auto bad = checkCoordinates(l, 1, nv)) {
        if (cut && bad->problem == FileProblem::Garbage) {
          return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside vertex " + std::to_string(nv));
        }
        return *bad;
      }
      ++nv;
    } else if (key == "f") {
      if (l.tokens.size() < 4 && cut) {
        return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside face " + std::to_string(nf));
      }
      for (std::size_t k = 1; k < l.tokens.size(); ++k) {
        const std::string_view t = l.tokens[k];
        std::int64_t id = 0;
        if (!parseInt(t.substr(0, t.find('/')), id)) {
          if (cut && k + 1 == l.tokens.size()) {
            return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside face " + std::to_string(nf));
          }
          return fail(FileProblem::Garbage, lineRef(l) + ": face " + std::to_string(nf) + " has the corner " +
                                                quoted(t) + ", which is not a vertex reference");
        }
        // CGAL skips from the id to the next space, at most 256 characters: a longer corner would
        // leave the rest of it to be read as further corners.
        const std::size_t idLength = std::min(t.find('/'), t.size());
        if (t.size() - idLength > 255) {
          return fail(FileProblem::Garbage, lineRef(l) + ": face " + std::to_string(nf) + " has a corner of " +
                                                std::to_string(t.size()) +
                                                " characters; after its vertex id, at most 255 are read");
        }
        if (id == 0 || (id < 0 && -id > nv)) {
          return fail(FileProblem::IndexOutOfRange, lineRef(l) + ": face " + std::to_string(nf) + " refers to vertex " +
                                                        std::to_string(id) + "; OBJ ids are 1-based and " +
                                                        std::to_string(nv) + " vertices precede this face");
        }
        if (id > nv) forward.push_back({l.number, nf, id});
      }
      ++nf;
    } else if (!std::isalpha(static_cast<unsigned char>(key[0]))) {
      return fail(FileProblem::Garbage, lineRef(l) + ": unexpected " + quoted(key) + " where an OBJ keyword should be");
    }
    // Other keywords (vt, vn, g, o, s, usemtl, mtllib, l, ...) carry nothing nrg uses.
  }
  for (const Ref& r : forward) {
    if (r.id > nv) {
      return fail(FileProblem::IndexOutOfRange,
                  "line " + std::to_string(r.line) + ": face " + std::to_string(r.face) + " refers to vertex " +
                      std::to_string(r.id) + ", but the file has " + std::to_string(nv) + " vertices (1-based ids)");
    }
  }
  if (nv == 0) return fail(FileProblem::Garbage, "no vertex ('v') lines found: this is not an OBJ mesh");
  FileCheck ok;
  ok.declaredVertices = nv;
  ok.declaredFaces = nf;
  return ok;
}

// ---------------------------------------------------------------------------------------- PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> plyType(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType::Int8;
  if (t == "uchar" || t == "uint8") return PlyType::UInt8;
  if (t == "short" || t == "int16") return PlyType::Int16;
  if (t == "ushort" || t == "uint16") return PlyType::UInt16;
  if (t == "int" || t == "int32") return PlyType::Int32;
  if (t == "uint" || t == "uint32") return PlyType::UInt32;
  if (t == "float" || t == "float32") return PlyType::Float32;
  if (t == "double" || t == "float64") return PlyType::Float64;
  return std::nullopt;
}

std::size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool isFloatType(PlyType t) {
  return t == PlyType::Float32 || t == PlyType::Float64;
}

/// Whether an integer fits a PLY integer type (CGAL reads an ASCII value through a wider type and
/// casts it, so 300 as a uchar would become 44).
bool fitsPlyInteger(PlyType t, std::int64_t v) {
  const auto fits = [v]<class T>(T) {
    return v >= std::numeric_limits<T>::min() && v <= std::numeric_limits<T>::max();
  };
  switch (t) {
    case PlyType::Int8: return fits(std::int8_t{});
    case PlyType::UInt8: return fits(std::uint8_t{});
    case PlyType::Int16: return fits(std::int16_t{});
    case PlyType::UInt16: return fits(std::uint16_t{});
    case PlyType::Int32: return fits(std::int32_t{});
    case PlyType::UInt32: return fits(std::uint32_t{});
    case PlyType::Float32:
    case PlyType::Float64: return true;
  }
  return false;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool list = false;
  PlyType countType = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

/// Reads one binary value as a double; false when the bytes run out.
bool readBinary(std::string_view bytes, std::size_t& pos, PlyType t, bool bigEndian, double& out) {
  const std::size_t n = plySize(t);
  if (pos + n > bytes.size()) return false;
  unsigned char buf[8];
  std::memcpy(buf, bytes.data() + pos, n);
  pos += n;
  if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(buf, buf + n);
  switch (t) {
    case PlyType::Int8: {
      std::int8_t v;
      std::memcpy(&v, buf, 1);
      out = v;
      break;
    }
    case PlyType::UInt8: {
      std::uint8_t v;
      std::memcpy(&v, buf, 1);
      out = v;
      break;
    }
    case PlyType::Int16: {
      std::int16_t v;
      std::memcpy(&v, buf, 2);
      out = v;
      break;
    }
    case PlyType::UInt16: {
      std::uint16_t v;
      std::memcpy(&v, buf, 2);
      out = v;
      break;
    }
    case PlyType::Int32: {
      std::int32_t v;
      std::memcpy(&v, buf, 4);
      out = v;
      break;
    }
    case PlyType::UInt32: {
      std::uint32_t v;
      std::memcpy(&v, buf, 4);
      out = v;
      break;
    }
    case PlyType::Float32: {
      float v;
      std::memcpy(&v, buf, 4);
      out = v;
      break;
    }
    case PlyType::Float64: {
      double v;
      std::memcpy(&v, buf, 8);
      out = v;
      break;
    }
  }
  return true;
}

FileCheck checkPly(std::string_view bytes) {
  LineReader reader(bytes);
  Line l;
  if (!reader.next(l, false) || l.tokens.size() != 1 || l.tokens[0] != "ply") {
    return fail(FileProblem::Garbage, "line 1: expected the keyword 'ply'; this is not a PLY file");
  }
  enum class Enc { Ascii, Little, Big } enc = Enc::Ascii;
  bool haveFormat = false, haveEnd = false;
  std::vector<PlyElement> elements;
  while (reader.next(l, false)) {
    if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data inside the PLY header");
    if (l.last && !l.endsNewline) return fail(FileProblem::Truncated, "the file ends inside the PLY header");
    // CGAL takes line 2 for the format line, whatever it holds.
    if (l.number == 2 && (l.tokens.empty() || l.tokens[0] != "format"))
      return fail(FileProblem::Garbage, "line 2: expected the PLY format line (e.g. 'format ascii 1.0')");
    if (l.tokens.empty()) continue;
    const std::string_view key = l.tokens[0];
    if (key == "end_header") {
      haveEnd = true;
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (l.tokens.size() != 3) return fail(FileProblem::Garbage, lineRef(l) + ": malformed format line");
      if (haveFormat) return fail(FileProblem::Garbage, lineRef(l) + ": a second format line");
      if (l.tokens[2] != "1.0") {
        return fail(FileProblem::Garbage,
                    lineRef(l) + ": unsupported PLY version " + quoted(l.tokens[2]) + " (1.0 is)");
      }
      if (l.tokens[1] == "ascii")
        enc = Enc::Ascii;
      else if (l.tokens[1] == "binary_little_endian")
        enc = Enc::Little;
      else if (l.tokens[1] == "binary_big_endian")
        enc = Enc::Big;
      else
        return fail(FileProblem::Garbage, lineRef(l) + ": unknown PLY format " + quoted(l.tokens[1]));
      haveFormat = true;
    } else if (key == "element") {
      PlyElement e;
      if (l.tokens.size() != 3 || !parseInt(l.tokens[2], e.count) || e.count < 0) {
        return fail(FileProblem::Garbage, lineRef(l) + ": malformed element line");
      }
      e.name = std::string(l.tokens[1]);
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) return fail(FileProblem::Garbage, lineRef(l) + ": property before any element");
      PlyProperty p;
      if (l.tokens.size() >= 5 && l.tokens[1] == "list") {
        const auto ct = plyType(l.tokens[2]);
        const auto it = plyType(l.tokens[3]);
        if (!ct || !it || isFloatType(*ct)) return fail(FileProblem::Garbage, lineRef(l) + ": malformed list property");
        p.list = true;
        p.countType = *ct;
        p.type = *it;
        p.name = std::string(l.tokens[4]);
      } else if (l.tokens.size() >= 3) {
        const auto t = plyType(l.tokens[1]);
        if (!t) return fail(FileProblem::Garbage, lineRef(l) + ": unknown property type " + quoted(l.tokens[1]));
        p.type = *t;
        p.name = std::string(l.tokens[2]);
      } else {
        return fail(FileProblem::Garbage, lineRef(l) + ": malformed property line");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      return fail(FileProblem::Garbage, lineRef(l) + ": unexpected " + quoted(key) + " in the PLY header");
    }
  }
  if (!haveEnd) return fail(FileProblem::Truncated, "the file ends inside the PLY header (no end_header)");
  if (!haveFormat) return fail(FileProblem::Garbage, "the PLY header has no format line");

  // CGAL's PLY reader trusts the property types (a mismatch crashes it), so only the layouts it
  // supports pass: float or double coordinates, int32 or uint32 index lists, unique names.
  std::int64_t nv = -1, nf = -1;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const auto& e = elements[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (elements[j].name == e.name)
        return fail(FileProblem::Garbage, "the PLY header declares '" + e.name + "' twice");
    }
    for (std::size_t a = 0; a < e.properties.size(); ++a) {
      for (std::size_t b = 0; b < a; ++b) {
        if (e.properties[a].name == e.properties[b].name) {
          return fail(FileProblem::Garbage,
                      "the '" + e.name + "' element declares the property '" + e.properties[a].name + "' twice");
        }
      }
    }
    if (e.properties.empty() && e.count > 0) {
      // Records of no bytes: a huge count would make any reader spin without consuming input.
      return fail(FileProblem::Garbage, "the PLY element '" + e.name + "' declares " + std::to_string(e.count) +
                                            " records but no properties");
    }
    if (e.name == "vertex") {
      for (const char* axis : {"x", "y", "z"}) {
        const auto p = std::find_if(e.properties.begin(), e.properties.end(),
                                    [&](const PlyProperty& q) { return q.name == axis; });
        if (p == e.properties.end() || p->list) {
          return fail(FileProblem::Garbage, std::string("the vertex element has no '") + axis + "' property");
        }
        if (!isFloatType(p->type)) {
          return fail(FileProblem::Garbage, std::string("the vertex coordinate '") + axis +
                                                "' must be float or double; convert the file (e.g. with MeshLab)");
        }
      }
      nv = e.count;
    } else if (e.name == "face") {
      const auto p = std::find_if(e.properties.begin(), e.properties.end(), [](const PlyProperty& q) {
        return q.name == "vertex_indices" || q.name == "vertex_index";
      });
      if (p == e.properties.end() || !p->list) {
        return fail(FileProblem::Garbage, "the face element has no 'vertex_indices' list");
      }
      if (p->type != PlyType::Int32 && p->type != PlyType::UInt32) {
        return fail(FileProblem::Garbage, "the face indices must be int or uint; convert the file (e.g. with MeshLab)");
      }
      nf = e.count;
    }
  }
  if (nv < 0) return fail(FileProblem::Garbage, "the PLY header declares no vertex element");

  const std::size_t bodyStart = reader.position();
  const std::size_t bodyBytes = bytes.size() - bodyStart;
  for (const auto& e : elements) {
    // Each element needs at least one byte per record: reject impossible counts early.
    std::size_t minRecord = 0;
    for (const auto& p : e.properties) minRecord += p.list ? plySize(p.countType) : plySize(p.type);
    if (enc == Enc::Ascii) minRecord = std::max<std::size_t>(1, e.properties.size());
    if (minRecord > 0 && static_cast<std::uint64_t>(e.count) > bodyBytes / minRecord + 1) {
      return fail(FileProblem::Truncated, "the header declares " + std::to_string(e.count) + " '" + e.name +
                                              "' records, more than the " + std::to_string(bodyBytes) +
                                              " bytes after the header can hold");
    }
  }

  auto coordinateError = [](std::int64_t v, const std::string& where) {
    return fail(FileProblem::NonFiniteCoordinate,
                where + "vertex " + std::to_string(v) + " has a non-finite coordinate; fix or remove that vertex");
  };
  auto indexError = [nv](std::int64_t f, double id, const std::string& where) {
    return fail(FileProblem::IndexOutOfRange, where + "face " + std::to_string(f) + " refers to vertex " +
                                                  std::to_string(static_cast<long long>(id)) + ", but the file has " +
                                                  std::to_string(nv) + " vertices (0-based ids)");
  };
  auto isXyz = [](const PlyElement& e, const PlyProperty& p) {
    return e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z");
  };
  auto isIndexList = [](const PlyElement& e, const PlyProperty& p) {
    return e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
  };

  if (enc == Enc::Ascii) {
    for (const auto& e : elements) {
      for (std::int64_t r = 0; r < e.count; ++r) {
        if (!reader.nextNonEmpty(l, false)) {
          return fail(FileProblem::Truncated, "the header declares " + std::to_string(e.count) + " '" + e.name +
                                                  "' records but the file ends after " + std::to_string(r));
        }
        if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data in an ASCII PLY body");
        const bool cut = l.last && !l.endsNewline;
        std::size_t t = 0;
        auto need = [&](std::size_t count) { return t + count <= l.tokens.size(); };
        auto shortRecord = [&]() {
          if (cut) return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside a '" + e.name + "' record");
          return fail(FileProblem::Garbage, lineRef(l) + ": '" + e.name + "' record " + std::to_string(r) +
                                                " has fewer values than the header declares");
        };
        for (const auto& p : e.properties) {
          std::int64_t n = 1;
          if (p.list) {
            if (!need(1)) return shortRecord();
            if (!parseInt(l.tokens[t], n) || n < 0 || !fitsPlyInteger(p.countType, n)) {
              return fail(FileProblem::Garbage, lineRef(l) + ": bad list length " + quoted(l.tokens[t]) +
                                                    " (a whole number that fits the declared count type)");
            }
            ++t;
          }
          if (!need(static_cast<std::size_t>(n))) return shortRecord();
          for (std::int64_t k = 0; k < n; ++k, ++t) {
            double x = 0;
            Num num = Num::Ok;
            if (isFloatType(p.type)) {
              num = parseDouble(l.tokens[t], x);
              // CGAL reads a float property as a float: beyond its range is infinite.
              if (num == Num::Ok && p.type == PlyType::Float32 && std::abs(x) > std::numeric_limits<float>::max())
                num = Num::NonFinite;
            } else {
              // An integer property must be a whole number: CGAL reads "1.5" as 1 and then ".5" as
              // the next value.
              std::int64_t i = 0;
              if (!parseInt(l.tokens[t], i)) {
                if (cut && t + 1 == l.tokens.size()) return shortRecord();
                return fail(FileProblem::Garbage, lineRef(l) + ": " + quoted(l.tokens[t]) +
                                                      " is not a whole number (property '" + p.name +
                                                      "' has an integer type)");
              }
              if (!fitsPlyInteger(p.type, i)) {
                return fail(FileProblem::Garbage, lineRef(l) + ": " + quoted(l.tokens[t]) +
                                                      " does not fit the integer type of property '" + p.name + "'");
              }
              x = static_cast<double>(i);
            }
            if (num == Num::Bad) {
              if (cut && t + 1 == l.tokens.size()) return shortRecord();
              return fail(FileProblem::Garbage, lineRef(l) + ": " + quoted(l.tokens[t]) + " is not a number");
            }
            if (num == Num::NonFinite && isXyz(e, p)) return coordinateError(r, lineRef(l) + ": ");
            if (isIndexList(e, p) && (x < 0 || x >= static_cast<double>(nv))) {
              return indexError(r, x, lineRef(l) + ": ");
            }
          }
        }
        // CGAL reads tokens, not lines: values left over would shift every later record.
        if (t != l.tokens.size()) {
          return fail(FileProblem::Garbage, lineRef(l) + ": '" + e.name + "' record " + std::to_string(r) +
                                                " has more values than the header declares");
        }
      }
    }
  } else {
    const bool big = enc == Enc::Big;
    std::size_t pos = bodyStart;
    for (const auto& e : elements) {
      for (std::int64_t r = 0; r < e.count; ++r) {
        for (const auto& p : e.properties) {
          double n = 1;
          if (p.list && !readBinary(bytes, pos, p.countType, big, n)) {
            return fail(FileProblem::Truncated, "the file ends inside '" + e.name + "' record " + std::to_string(r));
          }
          if (n < 0)
            return fail(FileProblem::Garbage,
                        "'" + e.name + "' record " + std::to_string(r) + " has a negative list length");
          const auto items = static_cast<std::size_t>(n);
          if (!isXyz(e, p) && !isIndexList(e, p)) {
            const std::size_t skip = items * plySize(p.type);
            if (pos + skip > bytes.size()) {
              return fail(FileProblem::Truncated, "the file ends inside '" + e.name + "' record " + std::to_string(r));
            }
            pos += skip;
            continue;
          }
          for (std::size_t k = 0; k < items; ++k) {
            double x = 0;
            if (!readBinary(bytes, pos, p.type, big, x)) {
              return fail(FileProblem::Truncated, "the file ends inside '" + e.name + "' record " + std::to_string(r));
            }
            if (isXyz(e, p) && !std::isfinite(x)) return coordinateError(r, "");
            if (isIndexList(e, p) && (x < 0 || x >= static_cast<double>(nv))) return indexError(r, x, "");
          }
        }
      }
    }
  }
  FileCheck ok;
  ok.declaredVertices = nv;
  ok.declaredFaces = std::max<std::int64_t>(nf, 0);
  return ok;
}

// ---------------------------------------------------------------------------------------- STL

FileCheck checkStlBinary(std::string_view bytes) {
  if (bytes.size() < 84) {
    return fail(FileProblem::Truncated,
                "a binary STL needs an 84-byte header, but the file has " + std::to_string(bytes.size()) + " bytes");
  }
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  const std::uint64_t expected = 84 + 50ULL * n;
  if (bytes.size() < expected) {
    return fail(FileProblem::Truncated, "the binary STL header declares " + std::to_string(n) + " triangles (" +
                                            std::to_string(expected) + " bytes) but the file has " +
                                            std::to_string(bytes.size()) + " bytes");
  }
  for (std::uint32_t t = 0; t < n; ++t) {
    for (int c = 3; c < 12; ++c) {  // skip the normal, check the corners
      float x = 0;
      std::memcpy(&x, bytes.data() + 84 + 50ULL * t + 4ULL * static_cast<unsigned>(c), 4);
      if (!std::isfinite(x)) {
        return fail(FileProblem::NonFiniteCoordinate,
                    "triangle " + std::to_string(t) + " has a non-finite corner coordinate; fix or remove it");
      }
    }
  }
  FileCheck ok;
  ok.declaredFaces = n;
  return ok;
}

FileCheck checkStlAscii(std::string_view bytes) {
  LineReader reader(bytes);
  Line l;
  std::int64_t facets = 0;
  int corners = -1;  // -1 outside a facet
  bool ended = false;
  while (reader.nextNonEmpty(l, false)) {
    if (l.binary) return fail(FileProblem::Garbage, lineRef(l) + ": binary data in an ASCII STL file");
    const std::string_view key = l.tokens[0];
    const bool cut = l.last && !l.endsNewline;
    if (key == "solid" || key == "outer" || key == "endloop") continue;
    if (key == "endsolid") {
      ended = true;
      break;
    }
    if (key == "facet") {
      corners = 0;
    } else if (key == "vertex") {
      if (corners < 0) return fail(FileProblem::Garbage, lineRef(l) + ": 'vertex' outside a facet");
      if (l.tokens.size() < 4) {
        if (cut) return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside a vertex");
        return fail(FileProblem::Garbage, lineRef(l) + ": a vertex needs 3 coordinates");
      }
      if (auto bad = checkCoordinates(l, 1, 3 * facets + corners)) {
        if (cut && bad->problem == FileProblem::Garbage) {
          return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside a vertex");
        }
        return fail(*bad->problem, lineRef(l) + ": facet " + std::to_string(facets) +
                                       (bad->problem == FileProblem::NonFiniteCoordinate
                                            ? " has a non-finite corner coordinate; fix or remove it"
                                            : " has a corner coordinate that is not a number"));
      }
      ++corners;
    } else if (key == "endfacet") {
      if (corners != 3) {
        return fail(FileProblem::Garbage, lineRef(l) + ": facet " + std::to_string(facets) + " has " +
                                              std::to_string(std::max(corners, 0)) + " corners instead of 3");
      }
      corners = -1;
      ++facets;
    } else {
      if (cut) return fail(FileProblem::Truncated, lineRef(l) + ": the file ends inside an STL keyword");
      return fail(FileProblem::Garbage, lineRef(l) + ": unexpected " + quoted(key) + " in an ASCII STL file");
    }
  }
  if (!ended) {
    return fail(FileProblem::Truncated,
                "the ASCII STL ends after " + std::to_string(facets) + " facets without 'endsolid'");
  }
  FileCheck ok;
  ok.declaredFaces = facets;
  return ok;
}

FileCheck checkStl(std::string_view bytes) {
  // A binary STL may also begin with "solid": its size settles it.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (bytes.size() == 84 + 50ULL * n) return checkStlBinary(bytes);
  }
  std::size_t i = 0;
  while (i < bytes.size() && isSpace(bytes[i])) ++i;
  const bool solid = bytes.substr(i, 5) == "solid";
  const bool text =
      std::none_of(bytes.begin(), bytes.end(), [](char c) { return isBinaryByte(static_cast<unsigned char>(c)); });
  if (solid && text) return checkStlAscii(bytes);
  if (text) return fail(FileProblem::Garbage, "neither an ASCII STL (no leading 'solid') nor a binary STL");
  return checkStlBinary(bytes);
}

}  // namespace

FileCheck checkMeshFile(std::string_view bytes, MeshFormat format) {
  if (allWhitespace(bytes)) return fail(FileProblem::Empty, "the file is empty");
  switch (format) {
    case MeshFormat::Off: return checkOff(bytes);
    case MeshFormat::Obj: return checkObj(bytes);
    case MeshFormat::Ply: return checkPly(bytes);
    case MeshFormat::Stl: return checkStl(bytes);
  }
  return fail(FileProblem::Garbage, "unknown format");
}

std::string withObjSpaces(std::string_view bytes) {
  std::string text(bytes);
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c != '\n' && isSpace(c); }, ' ');
  return text;
}

std::string withoutOffTextureKeyword(std::string_view bytes) {
  std::string text(bytes);
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (isSpace(text[pos])) {
      ++pos;
    } else if (text[pos] == '#') {
      pos = text.find('\n', pos);
      if (pos == std::string::npos) return text;
    } else {
      break;
    }
  }
  if (text.compare(pos, 2, "ST") == 0 && pos + 2 < text.size() && text[pos + 2] != 'C') text.erase(pos, 2);
  return text;
}

}  // namespace nrg
