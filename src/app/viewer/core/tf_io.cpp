#include "app/viewer/core/tf_io.hpp"

#include <exception>

namespace ll::app {

std::vector<std::string> listTfPresets() { return {}; }

bool loadTfInto(const std::string& spec, TransferFunction& tf, std::string& error) {
  (void)tf;
  error = "cannot load '" + spec + "': transfer-function JSON not available yet";
  return false;
}

bool saveTf(const TransferFunction& tf, const std::string& path, std::string& error) {
  (void)tf;
  error = "cannot save '" + path + "': transfer-function JSON not available yet";
  return false;
}

}  // namespace ll::app
