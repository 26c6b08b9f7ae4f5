#include "app/viewer/core/recent_files.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "core/atomic_file.hpp"

namespace ll::app {

std::filesystem::path recentFilesPath() {
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x)
    return std::filesystem::path(x) / "layerlens" / "recent-files.txt";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::filesystem::path(h) / ".config" / "layerlens" / "recent-files.txt";
  return {};
}

std::vector<std::string> readRecentFiles(const std::filesystem::path& file) {
  std::vector<std::string> list;
  if (file.empty()) return list;
  std::ifstream in(file);
  std::string line;
  while (list.size() < kMaxRecentFiles && std::getline(in, line))
    if (!line.empty()) list.push_back(line);
  return list;
}

std::vector<std::string> addRecentFile(std::vector<std::string> list, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(path, ec);
  const std::string p = (ec ? path : abs.lexically_normal()).string();
  list.erase(std::remove(list.begin(), list.end(), p), list.end());
  list.insert(list.begin(), p);
  if (list.size() > kMaxRecentFiles) list.resize(kMaxRecentFiles);
  return list;
}

bool writeRecentFiles(const std::vector<std::string>& list, const std::filesystem::path& file) {
  if (file.empty()) return false;
  try {
    writeAtomically(file, [&](const std::filesystem::path& tmp) {
      std::ofstream out(tmp);
      for (const auto& p : list) out << p << '\n';
      out.close();
      if (!out) throw std::runtime_error("cannot write " + tmp.string());
    });
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<FolderEntry> listFolder(const std::filesystem::path& folder) {
  std::vector<FolderEntry> out;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code e2;
    out.push_back({name, it->is_directory(e2)});
  }
  std::sort(out.begin(), out.end(), [](const FolderEntry& a, const FolderEntry& b) {
    return a.folder != b.folder ? a.folder : a.name < b.name;
  });
  return out;
}

}  // namespace ll::app
