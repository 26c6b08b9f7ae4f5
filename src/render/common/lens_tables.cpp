#include "render/common/lens_tables.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/huge_pages.hpp"
#include "lens/lens_tf.hpp"

namespace ll::render {

void LensTables::invalidate() {
  for (auto& e : lens_) e.exponent = -1.f;
  context_.exponent = -1.f;
  wordsDirty_ = true;
}

void LensTables::classify(const StepTables& s, const std::vector<BrickRange>& ranges, std::vector<std::uint8_t>& out) {
  OpacityRangeView r = s.range();
  out.resize(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) out[i] = r.any(ranges[i].lo, ranges[i].hi) ? 1 : 0;
}

void LensTables::build(Entry& e, const TransferFunction& tf, const BakedTf& baked, float exponent,
                       const std::vector<BrickRange>& ranges, bool sameZeros) {
  TfTableView v = baked.view();
  BakeOptions o;
  o.size = v.size;
  o.perBand = false;
  e.baked = BakedTf(tf, v.lo, v.hi, o);
  e.steps = StepTables(e.baked.view(), exponent);
  e.exponent = exponent;
  classify(e.steps, ranges, e.bricks);
  if (!sameZeros) {
    e.fine.clear();
    wordsDirty_ = true;
  }
}

void LensTables::prepare(const LensSet& set, const BakedTf& baked, float exponent, const StepTables& /*context*/,
                         const std::vector<std::uint8_t>& /*contextBricks*/, const std::vector<BrickRange>& ranges) {
  const TransferFunction& tf = baked.source();
  for (int l = 0; l < set.count && l < kMaxLenses; ++l) {
    const Lens& L = set.lenses[l];
    Entry& e = lens_[l];
    const bool sameTf = e.exponent > 0.f && e.band == L.band && e.mode == L.mode && e.boost == L.boost && e.xray == L.xray;
    if (sameTf && e.exponent == exponent) continue;
    e.band = L.band;
    e.mode = L.mode;
    e.boost = L.boost;
    e.xray = L.xray;
    // Only the step changed (progressive frames alternate two): the opacities that are zero stay
    // zero, so the skip flags stay.
    build(e, lensTransferFunction(tf, L), baked, exponent, ranges, sameTf);
  }
  if (set.contextFade != 1.f && (context_.exponent != exponent || contextFade_ != set.contextFade)) {
    const bool sameTf = context_.exponent > 0.f && contextFade_ == set.contextFade;
    contextFade_ = set.contextFade;
    build(context_, fadedTransferFunction(tf, set.contextFade), baked, exponent, ranges, sameTf);
  }
}

void LensTables::preparePackets(const LensSet& set, const StepTables& context, const std::vector<std::uint8_t>& contextFine,
                                const std::vector<BrickRange>& fineRanges, const SkipLevels& levels) {
  const int n = set.count < kMaxLenses ? set.count : kMaxLenses;
  const bool faded = set.contextFade != 1.f;
  const StepTables* tables[kMaxLenses + 1] = {faded ? &context_.steps : &context};
  for (int l = 0; l < n; ++l) tables[l + 1] = &lens_[l].steps;
  // One copy per frame: the tables are a few thousand entries, the copy microseconds.
  const std::size_t per = std::size_t(context.view().size) * 4;
  half_.resize(per * std::size_t(n + 1));
  for (int t = 0; t <= n; ++t) {
    const std::uint16_t* h = tables[t]->halfEntries();
    std::copy(h, h + per, half_.begin() + std::ptrdiff_t(per * std::size_t(t)));
  }
  if (fineRanges.empty()) {
    words_.clear();
    return;
  }
  auto fineOf = [&](Entry& e) -> const std::vector<std::uint8_t>& {
    if (e.fine.empty()) {
      e.fine = fineSkipFlags(fineRanges, e.steps.range(), e.bricks, coarseSkipFlags(e.bricks, levels), levels);
      markEmptyRadii(e.fine.data(), levels.fbx, levels.fby, levels.fbz);
    }
    return e.fine;
  };
  if (!wordsDirty_ && wordsCount_ == n && wordsFade_ == set.contextFade && words_.size() == fineRanges.size()) return;
  const std::vector<std::uint8_t>& c = faded ? fineOf(context_) : contextFine;
  const std::uint8_t* f[kMaxLenses] = {};
  for (int l = 0; l < n; ++l) f[l] = fineOf(lens_[l]).data();
  if (words_.capacity() < fineRanges.size()) {
    words_ = {};
    words_.reserve(fineRanges.size());
    adviseHugePages(words_.data(), fineRanges.size() * sizeof(std::uint32_t));
  }
  words_.resize(fineRanges.size());
  // One word per fine block (tens of millions for a 640^3 volume): parallel, on the caller's arena.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, words_.size(), 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      std::uint32_t w = std::uint32_t(c[i] & 7) | ((contextFine[i] & kFineOneLabel) ? kWordOneLabel : 0u) |
                        (std::uint32_t(c[i] >> kFineRadiusShift) << kWordRadiusShift);
      for (int l = 0; l < n; ++l)
        w |= (std::uint32_t(f[l][i] & 7) << (3 * (l + 1))) |
             (std::uint32_t(f[l][i] >> kFineRadiusShift) << (kWordRadiusShift + 3 * (l + 1)));
      words_[i] = w;
    }
  });
  wordsDirty_ = false;
  wordsCount_ = n;
  wordsFade_ = set.contextFade;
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
