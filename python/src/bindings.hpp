#pragma once
// The pybind11 extension `layerlens._layerlens` (docs/python.md). One registration function per
// module of the library; the pure-Python package (python/layerlens/) gives it its final shape.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>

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

// Set in the meta of a Volume that wraps a C-ordered numpy array indexed [i, j, k] (value "C"):
// the Volume stores the user's axes in reverse (dims (nk, nj, ni), worldFromVoxel = the affine
// with axes 0 and 2 swapped), and the bindings present them in the user's order. A meta entry,
// not a side table, so that it travels with the Volume (copies, renderers, outputs).
inline constexpr const char* kArrayOrderKey = "numpy_order";
bool wrapsCOrder(const Volume& v);

// `v` itself, or, for a Volume wrapping a C-ordered array, a copy stored in the user's axis
// order (in `scratch`): for code that indexes voxels (the T1 pipeline, mask scores, writers).
const Volume& inUserOrder(const Volume& v, std::optional<Volume>& scratch);

// A TF ready for a renderer: units resolved against the volume, then validated.
TransferFunction preparedTransferFunction(const TransferFunction& tf, const Volume& volume);

}  // namespace ll::py_bind
