#include "core/install_paths.hpp"

namespace ll {

std::filesystem::path executableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

std::filesystem::path shareDir() {
  const std::filesystem::path bin = executableDir();
  return bin.empty() ? bin : (bin / ".." / "share" / "layerlens").lexically_normal();
}

}  // namespace ll
