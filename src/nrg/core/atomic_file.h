// Atomic output files: write to a temporary file in the same folder, then rename over the target,
// so a reader never sees a partial file and a failed write leaves no file behind.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace nrg {

/// Writes `path` atomically. `writer` fills the stream; if it throws, or the stream fails, the
/// temporary file is removed, the target is untouched, and IoError (or the writer's exception)
/// propagates. `binary` opens the stream in binary mode.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary = false);

/// Throws IoError when the folder `path` would be written into does not exist. Commands call it
/// before their work for output files they write at the end.
void requireOutputFolderOf(const std::string& path);

/// Creates the output folder `dir` (and its parents) if missing. Throws IoError when it cannot be
/// created or is not a folder. Commands call it before their work, so a bad folder costs nothing.
void createOutputFolder(const std::string& dir);

/// Writes a whole string to `path` atomically.
void writeTextFileAtomically(const std::string& path, const std::string& text);

/// Reads a whole file into memory. Throws IoError when it cannot be opened or read.
[[nodiscard]] std::string readFileBytes(const std::string& path);

}  // namespace nrg
