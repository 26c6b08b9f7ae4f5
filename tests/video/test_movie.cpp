// MP4 movies: frame count, size and codec read back with the same libraries; atomic output.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"
#include "video/movie.hpp"

namespace ll::test {
namespace {

namespace fs = std::filesystem;

Image gradientFrame(int w, int h, int i) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      im.at(x, y) = Rgba8{std::uint8_t((x * 4 + i * 9) & 255), std::uint8_t(y * 5), std::uint8_t(i * 20), 255};
  return im;
}

TEST(Movie, FramesAndSizeReadBack) {
  if (!video::moviesAvailable()) GTEST_SKIP() << video::movieEncoderDescription();
  const fs::path dir = scratchDir();
  const fs::path out = dir / "seven.mp4";
  {
    video::MovieWriter w(out, 65, 49, video::MovieOptions{25});
    for (int i = 0; i < 7; ++i) w.add(gradientFrame(65, 49, i));
    EXPECT_FALSE(fs::exists(out)) << "the movie must appear only when finished";
    w.finish();
    EXPECT_EQ(w.frames(), 7);
  }
  ASSERT_TRUE(fs::exists(out));
  video::MovieInfo info = video::probeMovie(out);
  EXPECT_EQ(info.frames, 7);
  EXPECT_EQ(info.width, 66);  // 4:2:0: odd sizes go to the next even one
  EXPECT_EQ(info.height, 50);
  EXPECT_TRUE(info.codec == "h264" || info.codec == "mpeg4") << info.codec;
  EXPECT_NEAR(info.fps, 25.0, 0.01);
  // Nothing but the movie in the folder (no temporary left behind).
  int files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
}

TEST(Movie, UnfinishedLeavesNothing) {
  if (!video::moviesAvailable()) GTEST_SKIP() << video::movieEncoderDescription();
  const fs::path dir = scratchDir();
  {
    video::MovieWriter w(dir / "broken.mp4", 32, 32);
    w.add(gradientFrame(32, 32, 0));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(video::probeMovie(dir / "none.mp4"), InputError);
}

TEST(RenderMovie, TurntableToMp4) {
  if (!video::moviesAvailable()) GTEST_SKIP() << video::movieEncoderDescription();
  const fs::path dir = scratchDir();
  Volume v(Dims{24, 24, 24}, VoxelType::UInt8);
  for (int k = 4; k < 20; ++k)
    for (int j = 6; j < 18; ++j)
      for (int i = 2; i < 22; ++i) v.dataAs<std::uint8_t>()[v.index(i, j, k)] = 200;
  io::writeVolume(v, dir / "box.nii.gz");
  const fs::path out = dir / "turn.mp4";
  CliResult r = runCli("render " + (dir / "box.nii.gz").string() + " --movie " + out.string() +
                       " --frames 6 --movie-fps 12 --size 96x64");
  ASSERT_EQ(r.code, 0) << r.out;
  video::MovieInfo info = video::probeMovie(out);
  EXPECT_EQ(info.frames, 6);
  EXPECT_EQ(info.width, 96);
  EXPECT_EQ(info.height, 64);
  EXPECT_NEAR(info.fps, 12.0, 0.01);
  // One of -o and --movie.
  r = runCli("render " + (dir / "box.nii.gz").string() + " --movie " + out.string() + " -o x.png");
  EXPECT_EQ(r.code, 2) << r.out;
}

}  // namespace
}  // namespace ll::test
