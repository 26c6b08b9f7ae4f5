#pragma once
// LensTables: the CPU renderer's host-side state for the lens (issue 5). Per lens, the lens TF
// (lensTransferFunction: the context TF with the other bands' opacities scaled) is baked like the
// context TF (BakedTf over the same range and size), corrected for the frame's step (StepTables)
// and classified per brick for empty-space skipping. Rebuilt only when a lens's band, mode,
// boost or x-ray factor, the TF or the step changes; moving or resizing a lens costs nothing.
#include <cstdint>
#include <vector>

#include "lens/lens.hpp"
#include "render/common/skip_flags.hpp"
#include "render/common/step_tables.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "render/kernel/skip_grid.hpp"
#include "transfer/baked_tf.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::render {

class LensTables {
 public:
  // Forget every table (the TF changed).
  void invalidate();
  // Rebuild the fine words on the next preparePackets (the context's kFineOneLabel bits changed).
  void invalidateWords() { wordsDirty_ = true; }
  // Builds what `set` needs for a frame with this step exponent. context: the renderer's
  // step-corrected context tables and brick flags (used as they are when contextFade == 1).
  void prepare(const LensSet& set, const BakedTf& baked, float exponent, const StepTables& context,
               const std::vector<std::uint8_t>& contextBricks, const std::vector<BrickRange>& ranges);
  // What the CPU's ray packets need besides the classifier (after prepare): every table the set
  // uses in one binary16 array (table 0 the context, table 1 + l lens l; halfTables()), and per
  // fine block one word with each table's three skip bits at bit 3t, its empty-cube radius at
  // bit kWordRadiusShift + 3t (skip_grid.hpp) and contextFine's kFineOneLabel bit as
  // kWordOneLabel (fineWords(); empty without a fine level). contextFine: the renderer's fine
  // flags of the context table, radii included.
  void preparePackets(const LensSet& set, const StepTables& context, const std::vector<std::uint8_t>& contextFine,
                      const std::vector<BrickRange>& fineRanges, const SkipLevels& levels);
  const std::uint16_t* halfTables() const { return half_.empty() ? nullptr : half_.data(); }
  const std::uint32_t* fineWords() const { return words_.empty() ? nullptr : words_.data(); }
  // The classifier for the prepared set (valid until the next prepare/invalidate).
  LensClassifier classifier(const LensSet& set, const StepTables& context, const std::vector<std::uint8_t>& contextBricks,
                            const Camera& camera) const;

 private:
  struct Entry {
    int band = -1;
    LensMode mode = LensMode::Select;
    float boost = 0.f, xray = 0.f, exponent = -1.f;
    BakedTf baked;
    StepTables steps;
    std::vector<std::uint8_t> bricks;
    std::vector<std::uint8_t> fine;  // fine skip flags (preparePackets; empty: to build)
  };
  // sameZeros: the entry's TF is the same, only the step changed (keep its fine flags).
  void build(Entry& e, const TransferFunction& tf, const BakedTf& baked, float exponent,
             const std::vector<BrickRange>& ranges, bool sameZeros);
  static void classify(const StepTables& s, const std::vector<BrickRange>& ranges, std::vector<std::uint8_t>& out);

  Entry lens_[kMaxLenses];
  Entry context_;  // faded context (contextFade != 1)
  float contextFade_ = 1.f;
  std::vector<std::uint16_t> half_;
  std::vector<std::uint32_t> words_;
  bool wordsDirty_ = true;
  int wordsCount_ = -1;
  float wordsFade_ = 1.f;
};

}  // namespace ll::render
