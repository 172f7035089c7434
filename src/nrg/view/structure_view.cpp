// view.html for a structure folder: the page template (viewer/) with the folder's files embedded,
// JSON as text and PLY as base64 (RFC 4648), so the page needs no network and no server.
#include "nrg/view/structure_view.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/view/viewer_page.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string_view>

namespace nrg {

namespace {

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  auto byte = [&](std::size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(bytes[k])); };
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(n >> s) & 63];
  }
  if (i < bytes.size()) {
    const unsigned n = (byte(i) << 16) | (i + 1 < bytes.size() ? byte(i + 1) << 8 : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// JSON text that is safe inside a <script> element and plain ASCII: '<', '>' and '&' (which can
/// only occur inside JSON strings) become \u escapes, so no "</script" or "<!--" can appear.
std::string scriptSafeJson(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', true);
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

std::string htmlEscape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

nlohmann::json readJson(const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(readFileBytes(path.string()));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

void requireArray(const nlohmann::json& j, const char* key, const std::filesystem::path& path) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_array()) {
    throw InvalidInputError(path.string() + ": no '" + key + "' list; is this a file nrg wrote?");
  }
}

std::string readPly(const std::filesystem::path& path) {
  std::string bytes = readFileBytes(path.string());
  if (!bytes.starts_with("ply\n") && !bytes.starts_with("ply\r\n"))
    throw InvalidInputError(path.string() + ": not a PLY file");
  return bytes;
}

void replaceAll(std::string& text, std::string_view key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
}

}  // namespace

bool structureViewAvailable() {
  return detail::viewerPageAvailable();
}

StructureViewResult writeStructureView(const std::string& dir, const StructureViewOptions& options) {
  if (!detail::viewerPageAvailable()) {
    throw Error("this nrg was built without the viewer (CMake option NRG_BUILD_VIEWER=OFF); rebuild with it on");
  }
  const std::filesystem::path d(dir);
  if (!std::filesystem::is_directory(d)) throw InvalidInputError(dir + ": no such folder");
  const auto structurePath = d / "structure.json", meshPath = d / "structure.ply";
  for (const auto& p : {structurePath, meshPath}) {
    if (!std::filesystem::exists(p))
      throw InvalidInputError(p.string() + " is missing; write the folder with `nrg detect MESH --out DIR`");
  }
  const nlohmann::json structure = readJson(structurePath);
  for (const char* key : {"location_points", "curves", "patches"}) requireArray(structure, key, structurePath);

  StructureViewResult result;
  std::string data = "<script type=\"application/json\" id=\"nrg-structure\">" + scriptSafeJson(structure) +
                     "</script>\n<script type=\"application/octet-stream\" id=\"nrg-structure-ply\">" +
                     base64(readPly(meshPath)) + "</script>\n";
  const auto samplesPath = d / "samples.ply";
  if (std::filesystem::exists(samplesPath)) {
    data += "<script type=\"application/octet-stream\" id=\"nrg-samples-ply\">" + base64(readPly(samplesPath)) +
            "</script>\n";
    result.hasSamples = true;
  }
  const auto texelsPath = d / "texels.json";
  if (std::filesystem::exists(texelsPath)) {
    const nlohmann::json texels = readJson(texelsPath);
    requireArray(texels, "texels", texelsPath);
    data += "<script type=\"application/json\" id=\"nrg-texels\">" + scriptSafeJson(texels) + "</script>\n";
    result.hasTexels = true;
  }

  std::string title = options.title;
  if (title.empty()) {
    // "out/" normalizes to "out/", whose last element is empty: take its parent's name then.
    const auto folder = std::filesystem::absolute(d).lexically_normal();
    title = (folder.has_filename() ? folder : folder.parent_path()).filename().string();
  }
  std::string page = detail::viewerPageTemplate();
  replaceAll(page, "<!--NRG-TITLE-->", htmlEscape(title));
  replaceAll(page, "<!--NRG-DATA-->", data);
  result.path = (d / "view.html").string();
  result.bytes = page.size();
  writeTextFileAtomically(result.path, page);
  return result;
}

}  // namespace nrg
