#include "render/common/lens_tables.hpp"

#include "lens/lens_tf.hpp"

namespace ll::render {

void LensTables::invalidate() {
  for (auto& e : lens_) e.exponent = -1.f;
  context_.exponent = -1.f;
}

void LensTables::classify(const StepTables& s, const std::vector<BrickRange>& ranges, std::vector<std::uint8_t>& out) {
  OpacityRangeView r = s.range();
  out.resize(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) out[i] = r.any(ranges[i].lo, ranges[i].hi) ? 1 : 0;
}

void LensTables::build(Entry& e, const TransferFunction& tf, const BakedTf& baked, float exponent,
                       const std::vector<BrickRange>& ranges) {
  TfTableView v = baked.view();
  BakeOptions o;
  o.size = v.size;
  o.perBand = false;
  e.baked = BakedTf(tf, v.lo, v.hi, o);
  e.steps = StepTables(e.baked.view(), exponent);
  e.exponent = exponent;
  classify(e.steps, ranges, e.bricks);
}

void LensTables::prepare(const LensSet& set, const BakedTf& baked, float exponent, const StepTables& /*context*/,
                         const std::vector<std::uint8_t>& /*contextBricks*/, const std::vector<BrickRange>& ranges) {
  const TransferFunction& tf = baked.source();
  for (int l = 0; l < set.count && l < kMaxLenses; ++l) {
    const Lens& L = set.lenses[l];
    Entry& e = lens_[l];
    if (e.exponent == exponent && e.band == L.band && e.mode == L.mode && e.boost == L.boost && e.xray == L.xray) continue;
    e.band = L.band;
    e.mode = L.mode;
    e.boost = L.boost;
    e.xray = L.xray;
    build(e, lensTransferFunction(tf, L), baked, exponent, ranges);
  }
  if (set.contextFade != 1.f && (context_.exponent != exponent || contextFade_ != set.contextFade)) {
    contextFade_ = set.contextFade;
    build(context_, fadedTransferFunction(tf, set.contextFade), baked, exponent, ranges);
  }
}

LensClassifier LensTables::classifier(const LensSet& set, const StepTables& context,
                                      const std::vector<std::uint8_t>& contextBricks, const Camera& camera) const {
  LensClassifier c;
  c.lenses = set;
  if (c.lenses.count > kMaxLenses) c.lenses.count = kMaxLenses;
  c.viewForward = camera.forward;
  if (set.contextFade != 1.f) {
    c.context = ClassTable{context_.steps.view(), context_.steps.range(), context_.bricks.data()};
  } else {
    c.context = ClassTable{context.view(), context.range(), contextBricks.empty() ? nullptr : contextBricks.data()};
  }
  for (int l = 0; l < c.lenses.count; ++l)
    c.inside[l] = ClassTable{lens_[l].steps.view(), lens_[l].steps.range(), lens_[l].bricks.data()};
  return c;
}

}  // namespace ll::render
