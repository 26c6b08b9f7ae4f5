// layerlens._layerlens: errors, PNG, the version, and the per-module registrations.
#include <cstring>
#include <string>

#include "bindings.hpp"
#include "core/error.hpp"
#include "core/image.hpp"
#include "io/png.hpp"

namespace ll::py_bind {

namespace {

// Raises layerlens.InputError (or a subclass) with .file and .field; the classes live in the
// pure-Python part (layerlens/_errors.py) so that Python code can raise and subclass them too.
void raiseInputError(const char* cls, const char* what, const std::string& file, const std::string& field) {
  try {
    py::object type = py::module_::import("layerlens._errors").attr(cls);
    py::object exc = type(what, file, field);
    PyErr_SetObject(type.ptr(), exc.ptr());
  } catch (py::error_already_set&) {  // the extension imported outside its package
    PyErr_SetString(PyExc_ValueError, what);
  }
}

}  // namespace

void registerErrors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raiseInputError("InputError", e.what(), e.file(), e.field());
    } catch (const UnsupportedError& e) {
      raiseInputError("UnsupportedError", e.what(), "", "");
    } catch (const Error& e) {
      switch (e.kind()) {
        case ErrorKind::Input:
          raiseInputError("InputError", e.what(), "", "");
          break;
        case ErrorKind::Unsupported:
          raiseInputError("UnsupportedError", e.what(), "", "");
          break;
        case ErrorKind::Io:
          PyErr_SetString(PyExc_OSError, e.what());
          break;
        case ErrorKind::Internal:
          PyErr_SetString(PyExc_RuntimeError, e.what());
          break;
      }
    }
  });
}

}  // namespace ll::py_bind

PYBIND11_MODULE(_layerlens, m) {
  namespace py = pybind11;
  using namespace ll::py_bind;
  m.doc() = "LayerLens C++ core (use the `layerlens` package, not this module)";
  m.attr("__version__") = LAYERLENS_VERSION_STRING;
  registerErrors(m);
  registerVolume(m);
  registerTransfer(m);
  registerRender(m);
  registerMri(m);
  registerGesture(m);

  m.def(
      "write_png",
      [](py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> rgba,
         const std::filesystem::path& path) {
        if (rgba.ndim() != 3 || rgba.shape(2) != 4)
          throw py::value_error("write_png: expected a uint8 array of shape (H, W, 4)");
        ll::Image img(int(rgba.shape(1)), int(rgba.shape(0)));
        std::memcpy(img.data(), rgba.data(), img.pixelCount() * sizeof(ll::Rgba8));
        py::gil_scoped_release nogil;
        ll::io::writePng(img, path);
      },
      py::arg("rgba"), py::arg("path"), "Writes an (H, W, 4) uint8 array as an RGBA PNG (atomically).");
  m.def(
      "read_png",
      [](const std::filesystem::path& path) {
        ll::Image img;
        {
          py::gil_scoped_release nogil;
          img = ll::io::readPng(path);
        }
        py::array_t<std::uint8_t> out({py::ssize_t(img.height()), py::ssize_t(img.width()), py::ssize_t(4)});
        std::memcpy(out.mutable_data(), img.data(), img.pixelCount() * sizeof(ll::Rgba8));
        return out;
      },
      py::arg("path"), "Reads a PNG as an (H, W, 4) uint8 array.");
}
