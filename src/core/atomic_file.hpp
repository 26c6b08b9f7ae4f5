#pragma once
// Atomic output: write to a temporary "<folder>/.layerlens-tmp-<pid>-<random>-<name>" in the same
// folder, then rename over <path>. If the writer throws, the temporary is removed and <path> is
// untouched. A process killed mid-write (SIGKILL, power loss of the process, OOM killer) leaves
// only its temporary behind, never a half-written <path>; the next atomic write into that folder
// removes the temporaries of processes that no longer run (removeStaleTemporaries), and readers
// that list folders skip them (isTemporary).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string_view>

namespace ll {

// The name prefix of every temporary file or folder LayerLens writes.
inline constexpr std::string_view kTemporaryPrefix = ".layerlens-tmp-";

// Calls write(tmpPath); on success renames tmpPath to path. Creates the parent folder.
// Throws ll::Error(Io) naming the path if the rename fails.
void writeAtomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

// A fresh temporary name beside `path` that keeps path's file name at its end (writers that pick
// the format by extension, such as ITK's, see the real one) and names this process.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

// Whether p's file name is one of ours (a temporary of a running or a killed process).
bool isTemporary(const std::filesystem::path& p);

// Removes the temporaries in `folder` whose writing process is gone; the ones of running
// processes (this one included) stay. Returns how many were removed; never throws.
std::size_t removeStaleTemporaries(const std::filesystem::path& folder);

}  // namespace ll
