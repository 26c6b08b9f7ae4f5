#pragma once
// The parsers of the command-line vocabulary, one of each, shared by `layerlens` and the viewer:
// comma-separated number lists (--lens X,Y,R, --phong, --lens-depth, --background R,G,B) and
// image/window sizes (--size WxH|N). Enum choices (--view, --simd, --lens-mode, ...) are parsed
// with the name tables beside their enums (core/names.hpp). Every failure is an ll::InputError
// naming the option and what was expected.
#include <cstddef>
#include <string>
#include <vector>

namespace ll::scene {

// "1,2.5,-3" -> {1, 2.5, -3}. Every item must be a finite number; the count must lie in
// [minCount, maxCount]. `expect` says what the list means ("X,Y,R[,SOFT] in pixels").
std::vector<double> parseNumberList(const std::string& text, const std::string& field, const std::string& expect,
                                    std::size_t minCount = 1, std::size_t maxCount = 64);

struct Size2 {
  int width = 0, height = 0;
};

// "WxH" (or "WXH") or one number N for NxN, each side in [minSide, maxSide] pixels.
Size2 parseSize(const std::string& text, const std::string& field, int minSide = 1, int maxSide = 16384);

}  // namespace ll::scene
