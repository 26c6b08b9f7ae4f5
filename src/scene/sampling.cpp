#include "scene/sampling.hpp"

#include "core/error.hpp"
#include "lens/lens_tf.hpp"

namespace ll::scene {

render::LabelBandsView labelBandsFor(const std::string& sampling, const TransferFunction& tf,
                                     const std::string& field) {
  render::LabelBandsView v;
  bool on;
  if (sampling == "auto")
    on = tf.mode == TfMode::Disjoint;
  else if (sampling == "labels" || sampling == "label")
    on = true;
  else if (sampling == "trilinear")
    on = false;
  else
    throw InputError("", field, "expected auto|trilinear|labels, got '" + sampling + "'");
  if (!on) return v;
  const LabelIntervals l = labelIntervalsFrom(tf);
  for (int j = 0; j < l.count && j < render::LabelBandsView::kMax; ++j) {
    v.lo[j] = l.lo[j];
    v.hi[j] = l.hi[j];
    v.count = j + 1;
  }
  return v;
}

}  // namespace ll::scene
