#include "core/atomic_file.hpp"

#include <random>
#include <system_error>

#include "core/error.hpp"

namespace ll {

void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  std::random_device rd;
  // Keep the final extension(s) so extension-sniffing writers (ITK: .nii.gz) pick the right format.
  std::string name = path.filename().string();
  std::string tmpName = ".tmp-" + std::to_string(rd()) + "-" + name;
  fs::path tmp = path.parent_path() / tmpName;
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
