#include "video/movie.hpp"

#include <unistd.h>

#include <system_error>

#include "core/error.hpp"

#if defined(LAYERLENS_HAVE_FFMPEG)
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}
#endif

namespace ll::video {

#if defined(LAYERLENS_HAVE_FFMPEG)

namespace {

std::string avError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

// The H.264 encoder when this build has one, else MPEG-4 part 2 (always in libavcodec).
const AVCodec* pickEncoder() {
  if (const AVCodec* c = avcodec_find_encoder_by_name("libx264")) return c;
  if (const AVCodec* c = avcodec_find_encoder(AV_CODEC_ID_H264)) return c;
  return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

}  // namespace

bool moviesAvailable() { return pickEncoder() != nullptr; }

std::string movieEncoderDescription() {
  const AVCodec* c = pickEncoder();
  if (!c) return "no H.264 or MPEG-4 encoder in this FFmpeg build";
  return std::string(c->id == AV_CODEC_ID_H264 ? "H.264" : "MPEG-4 part 2") + " (" + c->name + ")";
}

struct MovieWriter::Impl {
  std::filesystem::path path, tmp;
  int width = 0, height = 0;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::int64_t frames = 0;
  bool finished = false;

  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    if (!finished && !tmp.empty()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
    }
  }

  void check(int rc, const char* what) const {
    if (rc < 0) throw Error(ErrorKind::Io, path.string() + ": " + what + ": " + avError(rc));
  }

  // Sends a frame (nullptr: flush) and writes every packet the encoder has ready.
  void encode(AVFrame* f) {
    check(avcodec_send_frame(codec, f), "encoding a frame");
    for (;;) {
      const int rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      check(rc, "encoding a frame");
      // Each frame lasts one tick of 1/fps: without a duration the MP4's last frame gets none and
      // players (and the frame count read back) drop it.
      if (packet->duration <= 0) packet->duration = 1;
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(fmt, packet), "writing a packet");
    }
  }
};

MovieWriter::MovieWriter(const std::filesystem::path& path, int width, int height, const MovieOptions& o)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (width < 2 || height < 2) throw InputError(path.string(), "--movie", "expected frames of at least 2 x 2 pixels");
  if (o.fps < 1 || o.fps > 240) throw InputError(path.string(), "--movie-fps", "expected 1..240 frames per second");
  const AVCodec* enc = pickEncoder();
  if (!enc) throw InputError(path.string(), "--movie", "this FFmpeg build has no H.264 or MPEG-4 encoder");
  // libx264 reports its statistics at the info level: keep the command's output to its own lines.
  av_log_set_level(AV_LOG_ERROR);
  m.path = path;
  m.width = width;
  m.height = height;
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  // The temporary keeps the .mp4 ending out of the way of the container guess: the format is named.
  m.tmp = path;
  m.tmp += ".tmp-" + std::to_string(::getpid());
  m.check(avformat_alloc_output_context2(&m.fmt, nullptr, "mp4", m.tmp.c_str()), "starting the MP4 container");
  m.stream = avformat_new_stream(m.fmt, nullptr);
  if (!m.stream) throw Error(ErrorKind::Io, path.string() + ": cannot add a video stream");
  m.codec = avcodec_alloc_context3(enc);
  // 4:2:0 needs even sizes: odd ones are scaled up by one pixel.
  m.codec->width = (width + 1) & ~1;
  m.codec->height = (height + 1) & ~1;
  m.codec->time_base = AVRational{1, o.fps};
  m.codec->framerate = AVRational{o.fps, 1};
  m.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  m.codec->gop_size = 2 * o.fps;
  if (enc->id == AV_CODEC_ID_H264) {
    av_opt_set(m.codec->priv_data, "crf", std::to_string(o.crf).c_str(), 0);
    av_opt_set(m.codec->priv_data, "preset", "medium", 0);
  } else {
    // MPEG-4 part 2 has no CRF: a bit rate of about 0.2 bits per pixel per frame looks clean.
    m.codec->bit_rate = std::int64_t(0.2 * double(m.codec->width) * m.codec->height * o.fps);
  }
  if (m.fmt->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  m.check(avcodec_open2(m.codec, enc, nullptr), "opening the encoder");
  m.check(avcodec_parameters_from_context(m.stream->codecpar, m.codec), "setting the stream");
  m.stream->time_base = m.codec->time_base;
  const int rc = avio_open(&m.fmt->pb, m.tmp.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) throw InputError(path.string(), "--movie", "cannot write the file: " + avError(rc));
  m.check(avformat_write_header(m.fmt, nullptr), "writing the MP4 header");
  m.frame = av_frame_alloc();
  m.frame->format = m.codec->pix_fmt;
  m.frame->width = m.codec->width;
  m.frame->height = m.codec->height;
  m.check(av_frame_get_buffer(m.frame, 0), "allocating a frame");
  m.packet = av_packet_alloc();
  m.sws = sws_getContext(width, height, AV_PIX_FMT_RGBA, m.codec->width, m.codec->height, AV_PIX_FMT_YUV420P,
                         SWS_BICUBIC, nullptr, nullptr, nullptr);
  if (!m.sws) throw Error(ErrorKind::Io, path.string() + ": cannot convert RGBA to YUV 4:2:0");
}

MovieWriter::~MovieWriter() = default;

void MovieWriter::add(const Image& image) {
  Impl& m = *impl_;
  LL_CHECK(!m.finished);
  LL_CHECK(image.width() == m.width && image.height() == m.height);
  m.check(av_frame_make_writable(m.frame), "preparing a frame");
  const std::uint8_t* src[1] = {reinterpret_cast<const std::uint8_t*>(image.data())};
  const int stride[1] = {4 * image.width()};
  sws_scale(m.sws, src, stride, 0, image.height(), m.frame->data, m.frame->linesize);
  m.frame->pts = m.frames++;
  m.encode(m.frame);
}

void MovieWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.encode(nullptr);
  m.check(av_write_trailer(m.fmt), "writing the MP4 trailer");
  m.check(avio_closep(&m.fmt->pb), "closing the file");
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) throw Error(ErrorKind::Io, m.path.string() + ": cannot rename the finished movie into place: " + ec.message());
  m.finished = true;
}

std::int64_t MovieWriter::frames() const { return impl_->frames; }
std::string MovieWriter::codecName() const { return impl_->codec->codec->name; }

MovieInfo probeMovie(const std::filesystem::path& path) {
  MovieInfo info;
  AVFormatContext* fmt = nullptr;
  int rc = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (rc < 0) throw InputError(path.string(), "", "cannot read the movie: " + avError(rc));
  AVCodecContext* dec = nullptr;
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto cleanup = [&] {
    av_frame_free(&frame);
    av_packet_free(&pkt);
    avcodec_free_context(&dec);
    avformat_close_input(&fmt);
  };
  try {
    if (avformat_find_stream_info(fmt, nullptr) < 0) throw InputError(path.string(), "", "no stream information");
    const AVCodec* codec = nullptr;
    const int s = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (s < 0 || !codec) throw InputError(path.string(), "", "no video stream");
    dec = avcodec_alloc_context3(codec);
    avcodec_parameters_to_context(dec, fmt->streams[s]->codecpar);
    if (avcodec_open2(dec, codec, nullptr) < 0) throw InputError(path.string(), "", "cannot open the decoder");
    info.codec = codec->name;
    info.width = dec->width;
    info.height = dec->height;
    const AVRational r = fmt->streams[s]->avg_frame_rate;
    info.fps = r.den ? double(r.num) / double(r.den) : 0.0;
    auto drain = [&] {
      while (avcodec_receive_frame(dec, frame) == 0) ++info.frames;
    };
    while (av_read_frame(fmt, pkt) >= 0) {
      if (pkt->stream_index == s && avcodec_send_packet(dec, pkt) >= 0) drain();
      av_packet_unref(pkt);
    }
    avcodec_send_packet(dec, nullptr);
    drain();
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
  return info;
}

#else  // built without FFmpeg

bool moviesAvailable() { return false; }
std::string movieEncoderDescription() {
  return "unavailable: LayerLens was built without FFmpeg (install libavcodec-dev libavformat-dev libswscale-dev "
         "libavutil-dev and rebuild)";
}
struct MovieWriter::Impl {};
MovieWriter::MovieWriter(const std::filesystem::path& path, int, int, const MovieOptions&) {
  throw InputError(path.string(), "--movie", "movies are " + movieEncoderDescription());
}
MovieWriter::~MovieWriter() = default;
void MovieWriter::add(const Image&) {}
void MovieWriter::finish() {}
std::int64_t MovieWriter::frames() const { return 0; }
std::string MovieWriter::codecName() const { return {}; }
MovieInfo probeMovie(const std::filesystem::path& path) {
  throw InputError(path.string(), "", "movies are " + movieEncoderDescription());
}

#endif

}  // namespace ll::video
