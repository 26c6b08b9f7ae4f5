// layerlens.Volume, read() and write(). Voxel (i, j, k) of a Volume is element [i, j, k] of its
// numpy view, as in nibabel. A Volume stores its first axis fastest; one that wraps a C-ordered
// array (last index fastest) stores the user's axes in reverse (see wrapsCOrder) and presents
// them in the user's order here, so both layouts are shared without a copy.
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

// worldFromVoxel with voxel axes 0 and 2 swapped (m * P, P the permutation; P = P^-1).
Mat4 swapAxes02(Mat4 m) {
  for (int r = 0; r < 4; ++r) std::swap(m.m[r][0], m.m[r][2]);
  return m;
}

// The user's voxel-to-world matrix (indices in the order of vol.array).
Mat4 userAffine(const Volume& v) {
  return wrapsCOrder(v) ? swapAxes02(v.worldFromVoxel()) : v.worldFromVoxel();
}

py::array affineOf(const Volume& v) {
  const Mat4 m = userAffine(v);
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = m.m[r][c];
  return a;
}

// vol.shape: (ni, nj, nk) in the user's order.
std::array<std::int64_t, 3> userShape(const Volume& v) {
  const Dims d = v.dims();
  if (wrapsCOrder(v)) return {d.z, d.y, d.x};
  return {d.x, d.y, d.z};
}

// The numpy view of a Volume's voxels, indexed [i, j, k] in the user's order: Fortran strides
// for a Volume stored as the user's axes, C strides for one wrapping a C-ordered array (the same
// bytes, axes reversed). `base` keeps the Volume alive while the view lives.
py::array viewOf(Volume& v, py::handle base) {
  const auto es = py::ssize_t(voxelSize(v.type()));
  const Dims d = v.dims();
  std::vector<py::ssize_t> shape{py::ssize_t(d.x), py::ssize_t(d.y), py::ssize_t(d.z)};
  std::vector<py::ssize_t> strides{es, es * py::ssize_t(d.x), es * py::ssize_t(d.x * d.y)};
  if (wrapsCOrder(v)) {
    std::swap(shape[0], shape[2]);
    std::swap(strides[0], strides[2]);
  }
  return py::array(dtypeOf(v.type()), shape, strides, v.data(), base);
}

// out[(x * ny + y) * nz + z] = in[(z * ny + y) * nx + x]: the voxels of `in` (dims n) with axes
// 0 and 2 swapped. Rows of `in` are read in order; numpy's copyto would do the same walk but
// needs the GIL, and this runs without it.
template <class T>
void reverseAxesCopy(const T* in, T* out, Dims n) {
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y) {
      const T* row = in + (z * n.y + y) * n.x;
      T* dst = out + y * n.z + z;
      const std::int64_t stride = n.y * n.z;
      for (std::int64_t x = 0; x < n.x; ++x) dst[x * stride] = row[x];
    }
}

// A Volume that owns its memory, with every field of `v`, whose numpy view is Fortran-ordered
// ("F") or C-ordered ("C"): the same voxels and world geometry, stored the other way round when
// the order changes.
Volume copyInOrder(const Volume& v, const std::string& order) {
  const bool wantC = order == "C" || (order == "K" && wrapsCOrder(v));
  if (order != "C" && order != "F" && order != "K")
    throw py::value_error("copy: expected order 'K' (keep), 'F' or 'C', got '" + order + "'");
  if (wantC == wrapsCOrder(v)) return v.clone();
  const Dims d = v.dims();
  Volume out(Dims{d.z, d.y, d.x}, v.type(), swapAxes02(v.worldFromVoxel()));
  switch (voxelSize(v.type())) {
    case 1:
      reverseAxesCopy(static_cast<const std::uint8_t*>(v.data()), static_cast<std::uint8_t*>(out.data()), d);
      break;
    case 2:
      reverseAxesCopy(static_cast<const std::uint16_t*>(v.data()), static_cast<std::uint16_t*>(out.data()),
                      d);
      break;
    default:
      LL_CHECK_EQ(voxelSize(v.type()), std::size_t(4));
      reverseAxesCopy(static_cast<const std::uint32_t*>(v.data()), static_cast<std::uint32_t*>(out.data()),
                      d);
      break;
  }
  out.setRescale(v.slope(), v.intercept());
  out.meta() = v.meta();
  if (wantC)
    out.meta()[kArrayOrderKey] = "C";
  else
    out.meta().erase(kArrayOrderKey);
  return out;
}

// "(2, 16, 128) bytes" for an error message.
std::string stridesOf(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.strides(i));
  return s + ") bytes";
}

// copy: False (the default) shares the array or raises ValueError saying why; True always
// copies; None shares when it can and copies otherwise (numpy's copy=None).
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
  // An array that is both (at most one axis longer than 1) is taken as Fortran: no reversal.
  const bool fOrder = (flags & py::detail::npy_api::NPY_ARRAY_F_CONTIGUOUS_) != 0;
  const bool cOrder = !fOrder && (flags & py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_) != 0;
  const bool aligned = (flags & py::detail::npy_api::NPY_ARRAY_ALIGNED_) != 0;
  const bool writeable = (flags & py::detail::npy_api::NPY_ARRAY_WRITEABLE_) != 0;
  const bool canBorrow = native && (fOrder || cOrder) && aligned && writeable;
  const bool mustCopy = !copy.is_none() && copy.cast<bool>();
  const bool mayCopy = copy.is_none() || mustCopy;
  if (canBorrow && !mustCopy) {
    // Zero-copy: the Volume points into the array; the array lives as long as the Volume. A
    // C-ordered array indexed [i, j, k] has k fastest: as stored it is the x-fastest Volume of
    // dims (nk, nj, ni) whose voxel (k, j, i) is the user's (i, j, k), so its worldFromVoxel is
    // the affine with axes 0 and 2 swapped. Every render is exact; the user sees (i, j, k).
    auto* keep = new py::object(arr);
    std::shared_ptr<void> owner(keep, [](void* p) {
      py::gil_scoped_acquire gil;
      delete static_cast<py::object*>(p);
    });
    const Dims stored = cOrder ? Dims{dims.z, dims.y, dims.x} : dims;
    auto v = std::make_shared<Volume>(
        Volume::borrow(stored, *type, cOrder ? swapAxes02(wfv) : wfv, arr.mutable_data(), std::move(owner)));
    v->meta()["format"] = "numpy";
    if (cOrder) v->meta()[kArrayOrderKey] = "C";
    return v;
  }
  if (!mayCopy) {
    const std::string name = dt.attr("str").cast<std::string>();
    std::string why = !(fOrder || cOrder)
                          ? "its memory is not contiguous (strides " + stridesOf(arr) +
                                ": a slice, a step or a transposed view); numpy.ascontiguousarray(a) makes "
                                "a contiguous copy"
                      : !native ? "its byte order (" + name +
                                      ") is not the machine's; "
                                      "a.astype(a.dtype.newbyteorder('=')) converts it"
                      : !aligned ? "it is not aligned; numpy.ascontiguousarray(a) makes an aligned copy"
                                 : "it is read-only; numpy.array(a) makes a writeable copy";
    throw py::value_error("from_numpy: the array cannot be shared without a copy: " + why +
                          ", or pass copy=True to copy it");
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
  const auto n = userShape(v);
  Vec3 sp = v.spacing();
  if (wrapsCOrder(v)) std::swap(sp.x, sp.z);
  s << "<layerlens.Volume " << n[0] << "x" << n[1] << "x" << n[2] << " " << voxelTypeName(v.type())
    << (wrapsCOrder(v) ? " (C order)" : "") << ", spacing (" << sp.x << ", " << sp.y << ", " << sp.z
    << ") mm, " << orientationCode(userAffine(v));
  if (v.slope() != 1.0 || v.intercept() != 0.0)
    s << ", value = " << v.slope() << " * stored + " << v.intercept();
  auto it = v.meta().find("path");
  if (it != v.meta().end()) s << ", from " << it->second;
  s << ">";
  return s.str();
}

}  // namespace

bool wrapsCOrder(const Volume& v) {
  auto it = v.meta().find(kArrayOrderKey);
  return it != v.meta().end() && it->second == "C";
}

const Volume& inUserOrder(const Volume& v, std::optional<Volume>& scratch) {
  if (!wrapsCOrder(v)) return v;
  scratch.emplace(copyInOrder(v, "F"));
  return *scratch;
}

void registerVolume(py::module_& m) {
  py::class_<Volume, VolumePtr>(m, "Volume", R"doc(A 3-D scalar image with geometry (RAS+ millimetres).

Voxel (i, j, k) is ``vol.array[i, j, k]`` (nibabel's convention) and ``vol.affine`` maps
(i, j, k, 1) to RAS+ mm. ``vol.array`` is a view of the voxels, Fortran-ordered (i fastest: files,
nibabel) or C-ordered (k fastest: a Volume over a C-ordered array), see ``vol.order``. The real
value of a voxel is ``slope * stored + inter``.)doc")
      .def_static("from_numpy", &fromNumpy, py::arg("array"), py::arg("affine") = py::none(),
                  py::arg("copy") = false,
                  R"doc(A Volume over a 3-D numpy array indexed [i, j, k] (nibabel's convention).

dtype: uint8, int16, uint16, int32 or float32 (anything else: TypeError).
affine: 4x4 voxel-to-world (RAS+ mm, as nibabel's); None: identity.
copy: False (default) shares the array's memory, C-ordered or Fortran-ordered contiguous,
aligned, writeable and in native byte order, and raises ValueError (saying why and how to fix
it) for any other array; True always copies (any layout); None shares when it can and copies
otherwise. A shared array stays alive as long as the Volume.)doc")
      .def_property_readonly(
          "array", [](py::object self) { return viewOf(self.cast<Volume&>(), self); },
          "The voxels as a writeable numpy view indexed [i, j, k], shape (ni, nj, nk): no copy.")
      .def_property_readonly(
          "order", [](const Volume& v) { return wrapsCOrder(v) ? "C" : "F"; },
          "'F' when vol.array is Fortran-ordered (i fastest, as files are), 'C' when C-ordered.")
      .def_property_readonly(
          "shape",
          [](const Volume& v) {
            const auto n = userShape(v);
            return py::make_tuple(n[0], n[1], n[2]);
          },
          "(ni, nj, nk)")
      .def_property_readonly(
          "dtype", [](const Volume& v) { return dtypeOf(v.type()); }, "The stored voxel type.")
      .def_property_readonly("affine", &affineOf,
                             "4x4 voxel-to-world matrix, RAS+ mm (a copy), as nibabel's.")
      .def_property_readonly(
          "spacing",
          [](const Volume& v) {
            Vec3 s = v.spacing();
            if (wrapsCOrder(v)) std::swap(s.x, s.z);
            return py::make_tuple(s.x, s.y, s.z);
          },
          "Voxel size in mm along i, j, k (the affine's column lengths).")
      .def_property_readonly(
          "orientation", [](const Volume& v) { return orientationCode(userAffine(v)); },
          "Axis codes of i, j, k as nibabel's aff2axcodes, e.g. 'LAS'.")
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
          "copy",
          [](const Volume& v, const std::string& order) {
            py::gil_scoped_release nogil;
            return std::make_shared<Volume>(copyInOrder(v, order));
          },
          py::arg("order") = "K",
          "A deep copy that owns its memory; order 'K' keeps vol.order, 'F' or 'C' sets it.")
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
        std::optional<Volume> scratch;  // a file stores i fastest: a C-ordered Volume is copied
        io::writeVolume(inUserOrder(v, scratch), path);
      },
      py::arg("volume"), py::arg("path"),
      "Writes by extension (.nii, .nii.gz, .nrrd, .mha, .mhd, .raw + sidecar), atomically, in the "
      "order of vol.array's indices (a C-ordered Volume is copied once: files store i fastest).");
}

}  // namespace ll::py_bind
