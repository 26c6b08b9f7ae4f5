#include "app/viewer/core/tf_io.hpp"

#include <exception>

#include "transfer/tf_io.hpp"

namespace ll::app {

std::vector<std::string> listTfPresets() {
  std::vector<std::string> names;
  try {
    for (const auto& p : listPresets()) names.push_back(p.name);
  } catch (const std::exception&) {
    // No preset folder readable: the editor simply offers none.
  }
  return names;
}

bool loadTfInto(const std::string& spec, const Volume& volume, TransferFunction& tf, std::string& error) {
  try {
    tf = resolveUnits(loadTransferFunction(spec), volume);
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

bool saveTf(const TransferFunction& tf, const std::string& path, std::string& error) {
  try {
    validateTransferFunction(tf, path);
    saveTransferFunction(tf, path);
    return true;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

}  // namespace ll::app
