#pragma once
// The TF editor's file side, on the transfer module's presets and JSON: errors come back as a
// message for the status line instead of an exception (a bad file must not close the viewer).
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::app {

std::vector<std::string> listTfPresets();
// spec: preset name or JSON path; the result is in the volume's data units.
bool loadTfInto(const std::string& spec, const Volume& volume, TransferFunction& tf, std::string& error);
bool saveTf(const TransferFunction& tf, const std::string& path, std::string& error);

}  // namespace ll::app
