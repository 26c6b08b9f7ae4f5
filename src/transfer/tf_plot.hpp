#pragma once
// A picture of a transfer function over a volume's histogram (`layerlens tf show --plot`), so a
// user can see what the TF does before rendering: the log-scaled histogram in grey, each band's
// trapezoid (weight 0..1) filled at low alpha in its colour with an outline, the combined opacity
// as a black curve (right axis 0..1), ticks in data units and a legend with each band's opacity.
#include <optional>

#include "core/image.hpp"
#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll {

struct TfPlotOptions {
  int width = 960, height = 420;
  // Value range of the x axis; default: the histogram's range, else the TF's support +- 10 %.
  std::optional<float> lo, hi;
};

Image plotTransferFunction(const TransferFunction& tf, const Histogram* histogram, const TfPlotOptions& options = {});

// Draws text with the built-in 5x7 bitmap font (upper case letters, digits, - . : / ( ) _ + =);
// lower case is drawn as upper case, other characters as blanks. scale >= 1 multiplies the pixels.
void drawText(Image& image, int x, int y, const std::string& text, Rgba8 color, int scale = 1);
int textWidth(const std::string& text, int scale = 1);

}  // namespace ll
