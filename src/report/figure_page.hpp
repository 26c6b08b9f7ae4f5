#pragma once
// The HTML page of a set of figures (index.html of `layerlens figures`): a heading, a few lines
// about the inputs, every figure as a linked thumbnail with its caption, and a link to the
// contact sheet; a table when it has one. All text is HTML-escaped; file names are relative to the page.
#include <filesystem>
#include <string>
#include <vector>

namespace ll::report {

struct PageFigure {
  std::string file;  // image file, relative to the page
  std::string caption;
};

// A table under the lines: a header row and rows of cells; rows listed in `marked` are
// highlighted (e.g. outliers, failures).
struct PageTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> marked;
};

struct FigurePage {
  std::string title;               // the <title>
  std::string heading;             // the <h1>
  std::vector<std::string> lines;  // one paragraph, a line each
  PageTable table;                 // none when it has no rows
  std::vector<PageFigure> figures;
  std::string sheet;  // contact sheet file ("" : no link)
};

// "&", "<", ">", '"' and "'" as entities.
std::string htmlEscape(const std::string& text);

std::string figurePageHtml(const FigurePage& page);

// Writes figurePageHtml(page) atomically (a temporary file, then rename).
void writeFigurePage(const FigurePage& page, const std::filesystem::path& path);

}  // namespace ll::report
