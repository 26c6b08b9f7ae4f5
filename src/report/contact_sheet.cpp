#include "report/contact_sheet.hpp"

#include <algorithm>

namespace ll::report {

Image contactSheet(const std::vector<std::vector<Image>>& rows, const SheetStyle& st) {
  int w = 0, h = 0, cols = 0;
  for (const auto& r : rows) {
    cols = std::max(cols, int(r.size()));
    for (const auto& i : r) {
      w = std::max(w, i.width());
      h = std::max(h, i.height());
    }
  }
  if (cols == 0) return {};
  const int nr = int(rows.size()), gap = st.gap;
  Image sheet(cols * w + (cols + 1) * gap, nr * h + (nr + 1) * gap, st.background);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const Image& i = rows[r][c];
      if (i.width() == 0) continue;
      const int ox = gap + int(c) * (w + gap), oy = gap + int(r) * (h + gap);
      for (int y = 0; y < i.height(); ++y) std::copy_n(&i.at(0, y), i.width(), &sheet.at(ox, oy + y));
    }
  return sheet;
}

}  // namespace ll::report
