#pragma once
// Where a program finds its data: relative to its own executable, in the build tree (build/bin,
// build/share/layerlens) as in an install (PREFIX/bin, PREFIX/share/layerlens). No path of the
// checkout or of the install prefix is compiled in.
#include <filesystem>

namespace ll {

// The folder holding the running executable (/proc/self/exe); empty when it cannot be read.
std::filesystem::path executableDir();

// executableDir()/../share/layerlens, normalised; empty when executableDir() is.
std::filesystem::path shareDir();

}  // namespace ll
