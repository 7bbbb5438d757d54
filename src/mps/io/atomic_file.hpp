#pragma once
/// Files that are either complete or absent: written to a temporary name, then renamed over the target.
#include <filesystem>
#include <string_view>

namespace mps {

/// Writes `bytes` to `path` atomically (a reader never sees a half-written file). `durable` also waits for
/// the bytes and the rename to reach the disk (fsync of the file and its folder), so that the file survives
/// a power cut or a reboot whole: for checkpoints.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes, bool durable = false);

}  // namespace mps
