#include "io/png.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ll::io {
namespace {
struct FileCloser {
  void operator()(FILE* f) const noexcept { if (f) std::fclose(f); }
};
using FilePtr = std::unique_ptr<FILE, FileCloser>;
}  // namespace

void writePng(const Image& image, const std::filesystem::path& path) {
  if (image.width() <= 0 || image.height() <= 0)
    throw Error(ErrorKind::Internal, path.string() + ": refusing to write an empty image");
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    FilePtr f(std::fopen(tmp.c_str(), "wb"));
    if (!f) throw Error(ErrorKind::Io, path.string() + ": cannot open for writing");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
      png_destroy_write_struct(&png, &info);
      throw Error(ErrorKind::Io, "libpng: out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      throw Error(ErrorKind::Io, path.string() + ": libpng write failed");
    }
    png_init_io(png, f.get());
    png_set_IHDR(png, info, png_uint_32(image.width()), png_uint_32(image.height()), 8, PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 6);
    png_write_info(png, info);
    for (int y = 0; y < image.height(); ++y)
      png_write_row(png, reinterpret_cast<png_const_bytep>(&image.at(0, y)));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(f.get()) != 0) throw Error(ErrorKind::Io, path.string() + ": write failed");
  });
}

Image readPng(const std::filesystem::path& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw InputError(path.string(), "", std::string("not a readable PNG: ") + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out(int(img.width), int(img.height));
  if (!png_image_finish_read(&img, nullptr, out.data(), 0, nullptr)) {
    png_image_free(&img);
    throw InputError(path.string(), "", std::string("PNG decode failed: ") + img.message);
  }
  return out;
}

}  // namespace ll::io
