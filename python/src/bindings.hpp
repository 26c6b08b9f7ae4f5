#pragma once
// The pybind11 extension `layerlens._layerlens` (docs/python.md). One registration function per
// module of the library; the pure-Python package (python/layerlens/) gives it its final shape.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::py_bind {

namespace py = pybind11;

// Volumes cross into Python by shared pointer: a Renderer and the Python object share one.
using VolumePtr = std::shared_ptr<Volume>;

void registerErrors(py::module_& m);
void registerVolume(py::module_& m);
void registerTransfer(py::module_& m);
void registerRender(py::module_& m);
void registerMri(py::module_& m);
void registerGesture(py::module_& m);

// A TF ready for a renderer: units resolved against the volume, then validated.
TransferFunction preparedTransferFunction(const TransferFunction& tf, const Volume& volume);

}  // namespace ll::py_bind
