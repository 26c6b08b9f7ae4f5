#pragma once
// Label-aware sampling of a layered volume (docs/lens.md): which label intervals the sampler
// keeps apart, from the user's choice and the TF. One rule for `render`/`bench` (--sampling),
// `figures`, the viewer and the Python package.
#include <string>

#include "render/kernel/labeled_sampler.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::scene {

// sampling: "auto" (on for a disjoint TF, such as a layered volume's bands), "labels" (on) or
// "trilinear" (off: count 0). The intervals are the TF's bands. Throws ll::InputError naming
// `field` for any other text.
render::LabelBandsView labelBandsFor(const std::string& sampling, const TransferFunction& tf,
                                     const std::string& field = "--sampling");

}  // namespace ll::scene
