// Atomic file writes: write to a temporary file beside the target, flush, then rename over it,
// so a crash never leaves a half-written calibration, preset or manifest.
#pragma once
#include <filesystem>
#include <string_view>

namespace furrow::io {

// Replaces `path` with `contents` atomically. Throws furrow::Error with the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file; throws furrow::Error("cannot read <path>: <reason>") on failure.
std::string read_file(const std::filesystem::path& path);

}  // namespace furrow::io
