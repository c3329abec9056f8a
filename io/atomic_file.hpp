#pragma once
// Output files appear whole or not at all: write beside the target, then rename.
#include <filesystem>
#include <string>

namespace flexmem::io {

// Writes `content` to `path` atomically; throws flexmem::Error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Creates `dir` (and parents) or throws flexmem::Error if it cannot be created or written.
void ensure_writable_directory(const std::filesystem::path& dir);

// The temporary name used for `path` while it is being written (same folder, hidden).
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

}  // namespace flexmem::io
