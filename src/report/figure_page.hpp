#pragma once
// The HTML page of a set of figures (index.html of `layerlens figures`): a heading, a few lines
// about the inputs, every figure as a linked thumbnail with its caption, and a link to the
// contact sheet. All text is HTML-escaped; file names are relative to the page.
#include <filesystem>
#include <string>
#include <vector>

namespace ll::report {

struct PageFigure {
  std::string file;  // image file, relative to the page
  std::string caption;
};

struct FigurePage {
  std::string title;               // the <title>
  std::string heading;             // the <h1>
  std::vector<std::string> lines;  // one paragraph, a line each
  std::vector<PageFigure> figures;
  std::string sheet;  // contact sheet file ("" : no link)
};

// "&", "<", ">", '"' and "'" as entities.
std::string htmlEscape(const std::string& text);

std::string figurePageHtml(const FigurePage& page);

// Writes figurePageHtml(page) atomically (a temporary file, then rename).
void writeFigurePage(const FigurePage& page, const std::filesystem::path& path);

}  // namespace ll::report
