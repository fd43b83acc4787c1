// Atomic file writes: write to a temporary file beside the target, flush, then rename over it,
// so a crash never leaves a half-written calibration, preset or manifest.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace furrow::io {

// Replaces `path` with `contents` atomically: after a crash or SIGKILL at any point the file holds
// either the old or the new contents. The data is fsynced before the rename and the directory after
// it, so the rename itself survives a power cut. An existing target keeps its permission bits; a
// symlink stays a symlink and the file it points at is replaced (the temporary file is written in
// the directory of the resolved target). Throws furrow::Error with the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

// The file `path` names once every symlink in its last component is followed (the path itself when
// it is no symlink or does not exist). Throws furrow::Error on a symlink loop.
std::filesystem::path resolve_symlinks(const std::filesystem::path& path);

// Reads a whole file; throws furrow::Error("cannot read <path>: <reason>") on failure, and when the
// file is larger than `max_bytes` (so a hostile or mistaken path cannot exhaust memory).
std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes = std::uint64_t(1) << 32);

}  // namespace furrow::io
