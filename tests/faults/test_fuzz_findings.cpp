// Regression tests of what the fuzz targets (fuzz/, docs/fuzzing.md) found.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "mri/outputs.hpp"
#include "transfer/tf_io.hpp"

using namespace ll;

// fuzz_layers_json: a number past double's range made nlohmann-json throw out_of_range (406),
// which the parser did not catch: the CLI died of an uncaught exception instead of exit 2.
TEST(FuzzFindings, LayersJsonNumberOverflowIsAnInputError) {
  EXPECT_THROW(mri::parseLayersJson("{\"format\": \"layerlens-layers/1\", \"volume\": 7E77777}", "/x/layers.json"),
               InputError);
}

// The same JSON library call in the transfer-function reader.
TEST(FuzzFindings, TransferFunctionNumberOverflowIsAnInputError) {
  EXPECT_THROW(parseTransferFunction("{\"bands\": [777777777777777777777E77777]}", "tf.json"), InputError);
}
