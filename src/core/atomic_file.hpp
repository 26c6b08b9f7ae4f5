#pragma once
// Atomic output: write to "<path>.tmp-XXXX" in the same folder, then rename over <path>.
// If the writer throws, the temporary is removed and <path> is untouched.
#include <filesystem>
#include <functional>
#include <string>

namespace ll {

// Calls write(tmpPath); on success renames tmpPath to path. Creates the parent folder.
// Throws ll::Error(Io) naming the path if the rename fails.
void writeAtomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

}  // namespace ll
