#pragma once
// MP4 movies from rendered frames, and reading one back (frame count, size, codec). H.264 when
// this FFmpeg build has an H.264 encoder (Debian's links libx264), else MPEG-4 part 2; 4:2:0
// chroma, so odd frame sizes are scaled to the next even size. The file appears only when
// finish() succeeds (written to a temporary beside it, then renamed).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "core/image.hpp"

namespace ll::video {

// False when LayerLens was built without the FFmpeg libraries (then MovieWriter throws).
bool moviesAvailable();
// "H.264 (libx264)", "MPEG-4 part 2 (mpeg4)" or why movies are unavailable.
std::string movieEncoderDescription();

struct MovieOptions {
  int fps = 30;
  int crf = 20;  // H.264 quality (lower: better, larger); MPEG-4 gets a matching bit rate
};

class MovieWriter {
 public:
  // Throws ll::InputError("--movie" ...) when movies are unavailable or the path's folder cannot
  // take the file, ll::Error(Io) when the encoder cannot start.
  MovieWriter(const std::filesystem::path& path, int width, int height, const MovieOptions& options = {});
  ~MovieWriter();  // without finish(): the temporary is removed, nothing is left behind
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  void add(const Image& frame);  // the size given to the constructor
  void finish();                 // flushes the encoder, writes the trailer, renames into place
  std::int64_t frames() const;
  std::string codecName() const;  // "h264" or "mpeg4"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct MovieInfo {
  std::int64_t frames = 0;  // decoded frames
  int width = 0, height = 0;
  std::string codec;        // "h264", "mpeg4", ...
  double fps = 0;
};
// Reads a movie back with the same libraries, decoding every frame. Throws ll::InputError.
MovieInfo probeMovie(const std::filesystem::path& path);

}  // namespace ll::video
