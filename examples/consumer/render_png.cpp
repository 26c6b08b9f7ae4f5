// The smallest LayerLens program: read a volume, render one frame with a transfer function
// preset on the CPU, write a PNG. Built against the installed package (CMakeLists.txt here).
//
//   render_png <volume> <preset name or TF file> <out.png> [size]
//
// Prints the image size and how many pixels the volume covers (not the background), which the
// package test checks. Exit codes as the layerlens command: 0 done, 2 bad input, 1 other errors.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/version.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "transfer/tf_io.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s <volume> <preset|tf.json> <out.png> [size]\n", argv[0]);
    return 2;
  }
  try {
    auto volume = std::make_shared<const ll::Volume>(ll::io::readVolume(argv[1]));
    ll::render::CpuRenderer renderer(volume);
    renderer.setTransferFunction(ll::loadTransferFunction(argv[2]));

    ll::render::ViewSpec view;
    view.view = ll::render::NamedView::Anterior;
    view.width = view.height = argc > 4 ? std::stoi(argv[4]) : 256;
    ll::render::Camera camera = ll::render::makeViewCamera(view, renderer.geometry());
    ll::Image image;
    ll::render::FrameStats stats = renderer.render(camera, ll::render::RenderSettings{}, image);
    ll::io::writePng(image, argv[3]);

    std::size_t covered = 0;
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
      const ll::Rgba8& p = image.data()[i];
      covered += (p.r | p.g | p.b) != 0;
    }
    std::printf("LayerLens %s: wrote %s %dx%d covered=%zu rays=%llu ms=%.1f\n", ll::kVersion, argv[3],
                image.width(), image.height(), covered, static_cast<unsigned long long>(stats.rays),
                stats.ms);
    return 0;
  } catch (const ll::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
