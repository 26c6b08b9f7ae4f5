#pragma once
// A contact sheet: images in rows on one page, each in a cell as large as the largest image,
// top-left aligned, with a gap around every cell (figures.png of `layerlens figures`).
#include <vector>

#include "core/image.hpp"

namespace ll::report {

struct SheetStyle {
  int gap = 8;  // pixels between cells and around the sheet
  Rgba8 background{255, 255, 255, 255};
};

// Width: cols * cellW + (cols + 1) * gap, cols the longest row; height: rows * cellH +
// (rows + 1) * gap. Empty rows keep their place. No images: an empty Image.
Image contactSheet(const std::vector<std::vector<Image>>& rows, const SheetStyle& style = {});

}  // namespace ll::report
