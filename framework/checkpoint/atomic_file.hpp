// Crash-safe file replacement: the text goes to a temporary file in the same directory,
// is fsync'ed, then renamed over the target and the directory is fsync'ed, so a reader
// (or a run killed at any moment) sees either the old file or the whole new one. The target
// is replaced, never written in place: a symbolic link there is replaced, not followed.
#pragma once

#include <filesystem>
#include <string>

namespace pois {

// Throws std::runtime_error naming the path and the OS error on any failure, and then
// leaves no temporary file behind.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace pois
