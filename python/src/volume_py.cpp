// layerlens.Volume, read() and write(). Voxel (i, j, k) of a Volume is element [i, j, k] of its
// numpy view, as in nibabel; the Volume keeps x fastest, so the view is Fortran-ordered.
#include <cmath>
#include <cstring>
#include <sstream>

#include "bindings.hpp"
#include "core/error.hpp"
#include "io/volume_io.hpp"

namespace ll::py_bind {

namespace {

py::dtype dtypeOf(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8:
      return py::dtype::of<std::uint8_t>();
    case VoxelType::Int16:
      return py::dtype::of<std::int16_t>();
    case VoxelType::UInt16:
      return py::dtype::of<std::uint16_t>();
    case VoxelType::Int32:
      return py::dtype::of<std::int32_t>();
    case VoxelType::Float32:
      break;
  }
  return py::dtype::of<float>();
}

// The voxel type of a numpy dtype (byte order aside), or nothing.
std::optional<VoxelType> voxelTypeOf(const py::dtype& dt) {
  const char k = dt.kind();
  const auto n = dt.itemsize();
  if (k == 'u' && n == 1) return VoxelType::UInt8;
  if (k == 'i' && n == 2) return VoxelType::Int16;
  if (k == 'u' && n == 2) return VoxelType::UInt16;
  if (k == 'i' && n == 4) return VoxelType::Int32;
  if (k == 'f' && n == 4) return VoxelType::Float32;
  return std::nullopt;
}

Mat4 matFromAffine(const py::object& affine) {
  if (affine.is_none()) return Mat4::identity();
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(affine);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error("affine: expected a 4x4 voxel-to-world matrix (RAS+ mm, as nibabel's)");
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      m.m[r][c] = a.at(r, c);
      if (!std::isfinite(m.m[r][c])) throw py::value_error("affine: expected finite numbers");
    }
  if (m.m[3][0] != 0 || m.m[3][1] != 0 || m.m[3][2] != 0 || m.m[3][3] != 1)
    throw py::value_error("affine: expected the last row to be [0, 0, 0, 1]");
  Mat4 inv;
  if (!invert(m, inv)) throw py::value_error("affine: expected an invertible matrix (non-zero voxel sizes)");
  return m;
}

py::array affineOf(const Volume& v) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = v.worldFromVoxel().m[r][c];
  return a;
}

// The numpy view of a Volume's voxels: shape (nx, ny, nz), Fortran strides; `base` keeps the
// Volume alive while the view lives.
py::array viewOf(Volume& v, py::handle base) {
  const auto es = py::ssize_t(voxelSize(v.type()));
  const Dims d = v.dims();
  std::vector<py::ssize_t> shape{py::ssize_t(d.x), py::ssize_t(d.y), py::ssize_t(d.z)};
  std::vector<py::ssize_t> strides{es, es * py::ssize_t(d.x), es * py::ssize_t(d.x * d.y)};
  return py::array(dtypeOf(v.type()), shape, strides, v.data(), base);
}

VolumePtr fromNumpy(py::object obj, py::object affine, py::object copy) {
  if (!py::isinstance<py::array>(obj))
    throw py::type_error("from_numpy: expected a numpy.ndarray, got " + std::string(py::str(obj.get_type())));
  py::array arr = py::reinterpret_borrow<py::array>(obj);
  const py::dtype dt = arr.dtype();
  std::optional<VoxelType> type = voxelTypeOf(dt);
  if (!type)
    throw py::type_error(
        "from_numpy: unsupported dtype " + dt.attr("name").cast<std::string>() +
        "; expected uint8, int16, uint16, int32 or float32 (e.g. array.astype(numpy.float32))");
  if (arr.ndim() != 3)
    throw py::value_error("from_numpy: expected a 3-D array indexed [i, j, k], got " +
                          std::to_string(arr.ndim()) +
                          " dimensions (take one frame of a 4-D array: array[..., t])");
  const Mat4 wfv = matFromAffine(affine);
  const Dims dims{arr.shape(0), arr.shape(1), arr.shape(2)};
  Volume::checkedByteSize(dims, *type, kDefaultMemoryCap, "numpy array");
  const int flags = arr.flags();
  const bool native = dt.attr("isnative").cast<bool>();
  const bool xFastest = (flags & py::detail::npy_api::NPY_ARRAY_F_CONTIGUOUS_) != 0;
  const bool aligned = (flags & py::detail::npy_api::NPY_ARRAY_ALIGNED_) != 0;
  const bool writeable = (flags & py::detail::npy_api::NPY_ARRAY_WRITEABLE_) != 0;
  const bool canBorrow = native && xFastest && aligned && writeable;
  const bool mustCopy = !copy.is_none() && copy.cast<bool>();
  const bool mayCopy = copy.is_none() || mustCopy;
  if (canBorrow && !mustCopy) {
    // Zero-copy: the Volume points into the array; the array lives as long as the Volume.
    auto* keep = new py::object(arr);
    std::shared_ptr<void> owner(keep, [](void* p) {
      py::gil_scoped_acquire gil;
      delete static_cast<py::object*>(p);
    });
    auto v = std::make_shared<Volume>(Volume::borrow(dims, *type, wfv, arr.mutable_data(), std::move(owner)));
    v->meta()["format"] = "numpy";
    return v;
  }
  if (!mayCopy) {
    std::string why = !xFastest  ? "its memory is not x-fastest (Fortran-ordered) contiguous"
                      : !native  ? "its byte order is not the machine's"
                      : !aligned ? "it is not aligned"
                                 : "it is read-only";
    throw py::value_error("from_numpy(copy=False): the array cannot be shared: " + why +
                          " (nibabel arrays and numpy.asfortranarray(a) are; a C-ordered array indexed "
                          "[k, j, i] is too, as a.T; or pass copy=None to copy it once)");
  }
  auto v = std::make_shared<Volume>(dims, *type, wfv);
  py::capsule unowned(v.get(), [](void*) {});  // a base that makes the view share, not copy
  py::object view = viewOf(*v, unowned);
  py::module_::import("numpy").attr("copyto")(view, arr, py::arg("casting") = "equiv");
  v->meta()["format"] = "numpy";
  return v;
}

std::string reprOf(const Volume& v) {
  std::ostringstream s;
  s.precision(4);
  const Vec3 sp = v.spacing();
  s << "<layerlens.Volume " << v.dims().x << "x" << v.dims().y << "x" << v.dims().z << " "
    << voxelTypeName(v.type()) << ", spacing (" << sp.x << ", " << sp.y << ", " << sp.z << ") mm, "
    << v.orientationCode();
  if (v.slope() != 1.0 || v.intercept() != 0.0)
    s << ", value = " << v.slope() << " * stored + " << v.intercept();
  auto it = v.meta().find("path");
  if (it != v.meta().end()) s << ", from " << it->second;
  s << ">";
  return s.str();
}

}  // namespace

void registerVolume(py::module_& m) {
  py::class_<Volume, VolumePtr>(m, "Volume", R"doc(A 3-D scalar image with geometry (RAS+ millimetres).

Voxel (i, j, k) is ``vol.array[i, j, k]`` (nibabel's convention); the memory is x fastest, so
``vol.array`` is a Fortran-ordered numpy view. The real value of a voxel is
``slope * stored + inter``.)doc")
      .def_static("from_numpy", &fromNumpy, py::arg("array"), py::arg("affine") = py::none(),
                  py::arg("copy") = py::none(),
                  R"doc(A Volume over a 3-D numpy array indexed [i, j, k] (nibabel's convention).

dtype: uint8, int16, uint16, int32 or float32 (anything else: TypeError).
affine: 4x4 voxel-to-world (RAS+ mm, as nibabel's); None: identity.
copy: None (default) shares the array's memory when it is x-fastest contiguous
(``array.flags.f_contiguous``: nibabel's arrays, ``numpy.asfortranarray(a)``, or ``a.T`` of a
C-ordered [k, j, i] array), aligned, writeable and in native byte order, and copies it once
otherwise; False never copies (ValueError when it cannot share); True always copies.
A shared array stays alive as long as the Volume.)doc")
      .def_property_readonly(
          "array", [](py::object self) { return viewOf(self.cast<Volume&>(), self); },
          "The stored voxels as a writeable numpy view (shape (nx, ny, nz), Fortran order): no copy.")
      .def_property_readonly(
          "shape", [](const Volume& v) { return py::make_tuple(v.dims().x, v.dims().y, v.dims().z); },
          "(nx, ny, nz)")
      .def_property_readonly(
          "dtype", [](const Volume& v) { return dtypeOf(v.type()); }, "The stored voxel type.")
      .def_property_readonly("affine", &affineOf,
                             "4x4 voxel-to-world matrix, RAS+ mm (a copy), as nibabel's.")
      .def_property_readonly(
          "spacing",
          [](const Volume& v) {
            const Vec3 s = v.spacing();
            return py::make_tuple(s.x, s.y, s.z);
          },
          "Voxel size in mm along i, j, k (the affine's column lengths).")
      .def_property_readonly(
          "orientation", [](const Volume& v) { return v.orientationCode(); },
          "Axis codes as nibabel's aff2axcodes, e.g. 'LAS'.")
      .def_property_readonly("slope", &Volume::slope)
      .def_property_readonly("inter", &Volume::intercept)
      .def("set_rescale", &Volume::setRescale, py::arg("slope"), py::arg("inter"),
           "Real value = slope * stored + inter (NIfTI scl_slope / scl_inter).")
      .def_property_readonly(
          "meta", [](const Volume& v) { return v.meta(); },
          "Facts from the reader (format, path, modality, frames, ...), a copy.")
      .def(
          "value_range",
          [](const Volume& v) {
            auto r = v.valueRange();
            return py::make_tuple(r.min, r.max);
          },
          "(min, max) of the real values, NaNs ignored.")
      .def(
          "copy", [](const Volume& v) { return std::make_shared<Volume>(v.clone()); },
          "A deep copy that owns its memory.")
      .def("__repr__", &reprOf);

  m.def(
      "read",
      [](const std::filesystem::path& path, int frame) {
        io::ReadOptions o;
        if (frame < 0) throw InputError(path.string(), "frame", "expected a 0-based frame index >= 0");
        o.frame = frame;
        py::gil_scoped_release nogil;
        return std::make_shared<Volume>(io::readVolume(path, o));
      },
      py::arg("path"), py::arg("frame") = 0,
      R"doc(Reads a volume: NIfTI-1/2, NRRD, MetaImage, a DICOM folder, RAW + JSON sidecar, InVesalius .inv3.

frame: the 3-D frame of a 4-D file (0-based). Raises layerlens.InputError naming the file and field.)doc");
  m.def(
      "write",
      [](const Volume& v, const std::filesystem::path& path) {
        py::gil_scoped_release nogil;
        io::writeVolume(v, path);
      },
      py::arg("volume"), py::arg("path"),
      "Writes by extension (.nii, .nii.gz, .nrrd, .mha, .mhd, .raw + sidecar), atomically.");
}

}  // namespace ll::py_bind
