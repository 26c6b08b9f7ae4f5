#pragma once
// Recorded hand-tracking sessions: leapjs-playback JSON (formatVersion 0.1, 1 and the packed 2)
// and LayerLens' own JSON lines (one header line, then one frame per line; see docs/gesture.md).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "gesture/hand_frame.hpp"

namespace ll::gesture {

struct Recording {
  std::string source;  // file name, for messages
  std::string format;  // "leapjs-playback/0.1", ".../1", ".../2", "layerlens-jsonl/1"
  std::string title;
  std::vector<HandFrame> frames;  // well-formed frames, in file order
  int malformed = 0;              // frames dropped (missing fields, wrong types, NaN, ...)
  std::string firstMalformed;     // the first drop's reason, for the summary
};

// Reads either format (detected from the first non-blank character and the first line).
// Throws ll::InputError naming the file and field when the file is not a recording at all;
// single broken frames are dropped and counted instead.
Recording readRecording(const std::filesystem::path& path);
Recording parseRecording(const std::string& text, const std::string& source);

// The JSON-lines header and frame writer. `url` is where the frames came from.
void writeJsonLinesHeader(std::ostream& os, const std::string& url);
void writeJsonLinesFrame(std::ostream& os, const HandFrame& f);

}  // namespace ll::gesture
