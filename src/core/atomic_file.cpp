#include "core/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <random>
#include <string>
#include <system_error>

#include "core/error.hpp"

namespace ll {

namespace fs = std::filesystem;

fs::path temporaryPathFor(const fs::path& path) {
  std::random_device rd;
  return path.parent_path() / (std::string(kTemporaryPrefix) + std::to_string(::getpid()) + "-" +
                               std::to_string(rd()) + "-" + path.filename().string());
}

bool isTemporary(const fs::path& p) { return p.filename().string().rfind(kTemporaryPrefix, 0) == 0; }

std::size_t removeStaleTemporaries(const fs::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder.empty() ? fs::path(".") : folder, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(kTemporaryPrefix, 0) != 0) continue;
    // ".layerlens-tmp-<pid>-...": kill(pid, 0) fails with ESRCH only when no such process runs.
    // (A reused pid keeps a stale temporary until that process ends: harmless, it is ignored.)
    std::size_t pos = kTemporaryPrefix.size(), end = pos;
    while (end < name.size() && name[end] >= '0' && name[end] <= '9') ++end;
    if (end == pos || end - pos > 9 || end >= name.size() || name[end] != '-') continue;
    const pid_t pid = pid_t(std::stol(name.substr(pos, end - pos)));
    if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

void writeAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  removeStaleTemporaries(path.parent_path());
  const fs::path tmp = temporaryPathFor(path);
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(ErrorKind::Io, path.string() + ": cannot write: " + ec.message());
  }
}

}  // namespace ll
