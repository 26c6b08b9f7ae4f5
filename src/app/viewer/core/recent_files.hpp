#pragma once
// The viewer's recent-files list and the folder listing its file dialog shows (Debian 12
// packages no native file-dialog library for GLFW, so the dialog is drawn in ImGui over this).
#include <filesystem>
#include <string>
#include <vector>

namespace ll::app {

inline constexpr std::size_t kMaxRecentFiles = 10;

// $XDG_CONFIG_HOME/layerlens/recent-files.txt, else ~/.config/layerlens/recent-files.txt
// (XDG Base Directory spec); empty when neither variable is set.
std::filesystem::path recentFilesPath();

// One path a line, most recent first; a missing or unreadable file is an empty list.
std::vector<std::string> readRecentFiles(const std::filesystem::path& file);
// `path` to the front (absolute; an earlier copy goes), at most kMaxRecentFiles kept.
std::vector<std::string> addRecentFile(std::vector<std::string> list, const std::filesystem::path& path);
// Writes the list atomically; false (nothing thrown) when the folder cannot be written: a
// read-only home must not stop the viewer.
bool writeRecentFiles(const std::vector<std::string>& list, const std::filesystem::path& file);

struct FolderEntry {
  std::string name;
  bool folder = false;  // a folder (a DICOM series or a `layerlens mri` output opens as a folder too)
};
// The entries of a folder, folders first, then files, each sorted by name; hidden ones (a
// leading '.') left out. Unreadable folder: empty.
std::vector<FolderEntry> listFolder(const std::filesystem::path& folder);

}  // namespace ll::app
