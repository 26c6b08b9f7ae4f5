// DICOM through GDCM (ITK's GDCMSeriesFileNames to group a folder into series; dicom_frames.cpp
// reads each file, one slice per frame). We stack slice by slice rather than with ITK's
// ImageSeriesReader because that one assumes parallel, evenly spaced slices: with gantry tilt or
// uneven spacing it would silently skew. Such series, and multi-frame objects whose frames are
// tilted or unevenly spaced, are resampled here onto an orthogonal grid (as dcm2niix does), or
// refused.
#include <itkGDCMSeriesFileNames.h>

#include "io/dicom_scan.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/dicom_frames.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/itk_support.hpp"

namespace ll::io::detail {

namespace fs = std::filesystem;

namespace {

Mat4 rasFromLps(const Vec3& e1, const Vec3& e2, const Vec3& e3, const Vec3& origin) {
  Mat4 m = Mat4::identity();
  const Vec3 cols[3] = {e1, e2, e3};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m.m[r][c] = (r < 2 ? -1.0 : 1.0) * cols[c][r];
  for (int r = 0; r < 3; ++r) m.m[r][3] = (r < 2 ? -1.0 : 1.0) * origin[r];
  return m;
}

// Stores float HU into the tightest integer Volume when all values are whole, else float32.
Volume makeVolume(Dims dims, const Mat4& wfv, const std::vector<float>& vals, std::uint64_t cap, const std::string& file) {
  bool whole = true;
  float lo = 0, hi = 0;
  if (!vals.empty()) lo = hi = vals[0];
  for (float v : vals) {
    if (v != std::nearbyint(v)) whole = false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  VoxelType t = VoxelType::Float32;
  if (whole && lo >= -32768 && hi <= 32767) t = VoxelType::Int16;
  else if (whole && lo >= 0 && hi <= 65535) t = VoxelType::UInt16;
  checkVolumeSize(dims, t, cap, file);
  Volume v(dims, t, wfv, cap);
  convertBuffer(vals.data(), FileType::Float32, v.data(), t, vals.size(), false);
  return v;
}

Volume stackSeries(std::vector<DicomSlice>& slices, const std::string& folder, const ReadOptions& opt) {
  const DicomSlice& s0 = slices.front();
  for (const DicomSlice& s : slices) {
    if (s.nx != s0.nx || s.ny != s0.ny)
      throw InputError(s.file, "Rows/Columns", "expected every slice of the series to be " + std::to_string(s0.nx) + "x" +
                                                   std::to_string(s0.ny));
    if (length(s.row - s0.row) > 1e-3 || length(s.col - s0.col) > 1e-3)
      throw InputError(s.file, "ImageOrientationPatient", "expected the same orientation in every slice of the series");
    if (std::fabs(s.dx - s0.dx) > 1e-4 || std::fabs(s.dy - s0.dy) > 1e-4)
      throw InputError(s.file, "PixelSpacing", "expected the same pixel spacing in every slice of the series");
  }
  const Vec3 n = normalize(cross(s0.row, s0.col));
  std::sort(slices.begin(), slices.end(), [&](const DicomSlice& a, const DicomSlice& b) { return dot(a.ipp, n) < dot(b.ipp, n); });
  const std::size_t nz = slices.size();
  std::vector<double> pos(nz);
  for (std::size_t k = 0; k < nz; ++k) pos[k] = dot(slices[k].ipp, n);
  const Dims inPlane{s0.nx, s0.ny, std::int64_t(nz)};
  checkVolumeSize(inPlane, VoxelType::Float32, opt.memoryCap, folder);

  if (nz == 1) {
    const double dz = s0.thickness > 0 ? s0.thickness : 1.0;
    Mat4 m = rasFromLps(s0.row * s0.dx, s0.col * s0.dy, n * dz, s0.ipp);
    Volume v = makeVolume(inPlane, m, s0.pixels, opt.memoryCap, folder);
    v.meta()["dicom_slices"] = "1";
    return v;
  }
  for (std::size_t k = 1; k < nz; ++k)
    if (!(pos[k] - pos[k - 1] > 1e-4))
      throw InputError(slices[k].file, "ImagePositionPatient",
                       "expected distinct slice positions, two slices lie at " + std::to_string(pos[k]) + " mm");
  // Tilt: the stacking direction (first to last slice) leaves the slice normal.
  const Vec3 span = slices.back().ipp - slices.front().ipp;
  const Vec3 stackDir = normalize(span);
  const double tiltDeg = std::acos(std::min(1.0, std::fabs(dot(stackDir, n)))) * 180.0 / M_PI;
  std::vector<double> gaps(nz - 1);
  for (std::size_t k = 1; k < nz; ++k) gaps[k - 1] = pos[k] - pos[k - 1];
  const auto [gmin, gmax] = std::minmax_element(gaps.begin(), gaps.end());
  const double meanGap = (pos.back() - pos.front()) / double(nz - 1);
  const bool uneven = (*gmax - *gmin) > 0.01 * meanGap + 1e-3;
  const bool tilted = tiltDeg > 0.05;

  std::vector<float> vals;
  if (!tilted && !uneven) {
    vals.resize(std::size_t(inPlane.count()));
    const std::size_t per = std::size_t(s0.nx * s0.ny);
    for (std::size_t k = 0; k < nz; ++k) std::copy(slices[k].pixels.begin(), slices[k].pixels.end(), vals.begin() + long(k * per));
    Mat4 m = rasFromLps(s0.row * s0.dx, s0.col * s0.dy, span / double(nz - 1), s0.ipp);
    Volume v = makeVolume(inPlane, m, vals, opt.memoryCap, folder);
    v.meta()["dicom_slices"] = std::to_string(nz);
    return v;
  }
  std::ostringstream why;
  why.precision(3);
  if (tilted) why << "gantry tilt " << tiltDeg << " deg";
  if (tilted && uneven) why << " and ";
  if (uneven) why << "uneven slice spacing " << *gmin << ".." << *gmax << " mm";
  if (opt.dicomRefuseResample)
    throw InputError(folder, tilted ? "GantryDetectorTilt" : "ImagePositionPatient",
                     "expected parallel, evenly spaced slices; the series has " + why.str() +
                         " (allow resampling onto an orthogonal grid to read it)");

  // Output grid: e1 = row, e3 = the stacking direction made orthogonal to e1, e2 = e3 x e1.
  const Vec3 e1 = s0.row;
  Vec3 e3 = normalize(stackDir - e1 * dot(stackDir, e1));
  if (dot(e3, n) < 0) e3 = -e3;
  const Vec3 e2 = cross(e3, e1);
  // z step: the smallest gap that is still typical (>= half the median), along e3, so thin
  // slices keep their resolution without one odd short step inflating the grid.
  std::vector<double> g3(nz - 1);
  for (std::size_t k = 1; k < nz; ++k) g3[k - 1] = std::fabs(dot(slices[k].ipp - slices[k - 1].ipp, e3));
  std::vector<double> sorted = g3;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  double dz = median;
  for (double g : sorted)
    if (g >= 0.5 * median) { dz = g; break; }
  const double dx = s0.dx, dy = s0.dy;
  // Extent of every slice's corners in (e1, e2, e3).
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const DicomSlice& s : slices)
    for (int c = 0; c < 4; ++c) {
      const Vec3 p = s.ipp + s.row * (s.dx * double((c & 1) ? s.nx - 1 : 0)) + s.col * (s.dy * double((c & 2) ? s.ny - 1 : 0));
      const Vec3 q{dot(p, e1), dot(p, e2), dot(p, e3)};
      lo = vmin(lo, q);
      hi = vmax(hi, q);
    }
  const Dims out{std::int64_t(std::floor((hi.x - lo.x) / dx + 1e-6)) + 1, std::int64_t(std::floor((hi.y - lo.y) / dy + 1e-6)) + 1,
                 std::int64_t(std::floor((hi.z - lo.z) / dz + 1e-6)) + 1};
  checkVolumeSize(out, VoxelType::Float32, opt.memoryCap, folder);
  float fill = s0.pixels.empty() ? 0.f : s0.pixels[0];
  for (const DicomSlice& s : slices)
    for (float v : s.pixels) fill = std::min(fill, v);
  vals.assign(std::size_t(out.count()), fill);
  const Vec3 origin = e1 * lo.x + e2 * lo.y + e3 * lo.z;
  auto bilinear = [&](const DicomSlice& s, const Vec3& p, float& v) {
    const Vec3 d = p - s.ipp;
    const double u = dot(d, s.row) / s.dx, w = dot(d, s.col) / s.dy;
    if (u < -0.5 || w < -0.5 || u > double(s.nx) - 0.5 || w > double(s.ny) - 0.5) return false;
    const double uc = std::clamp(u, 0.0, double(s.nx - 1)), wc = std::clamp(w, 0.0, double(s.ny - 1));
    const auto i0 = std::min<std::int64_t>(std::int64_t(uc), s.nx - 2 < 0 ? 0 : s.nx - 2);
    const auto j0 = std::min<std::int64_t>(std::int64_t(wc), s.ny - 2 < 0 ? 0 : s.ny - 2);
    const auto i1 = std::min(i0 + 1, s.nx - 1), j1 = std::min(j0 + 1, s.ny - 1);
    const double fu = uc - double(i0), fw = wc - double(j0);
    const float* px = s.pixels.data();
    const double a = px[j0 * s.nx + i0] * (1 - fu) + px[j0 * s.nx + i1] * fu;
    const double b = px[j1 * s.nx + i0] * (1 - fu) + px[j1 * s.nx + i1] * fu;
    v = float(a * (1 - fw) + b * fw);
    return true;
  };
  for (std::int64_t k = 0; k < out.z; ++k)
    for (std::int64_t j = 0; j < out.y; ++j)
      for (std::int64_t i = 0; i < out.x; ++i) {
        const Vec3 p = origin + e1 * (dx * double(i)) + e2 * (dy * double(j)) + e3 * (dz * double(k));
        const double sp = dot(p, n);
        if (sp < pos.front() - 1e-6 || sp > pos.back() + 1e-6) continue;
        std::size_t hiK = std::size_t(std::upper_bound(pos.begin(), pos.end(), sp) - pos.begin());
        if (hiK >= nz) hiK = nz - 1;
        const std::size_t loK = hiK - 1;
        const double t = std::clamp((sp - pos[loK]) / (pos[hiK] - pos[loK]), 0.0, 1.0);
        float a, b;
        if (!bilinear(slices[loK], p, a) || !bilinear(slices[hiK], p, b)) continue;
        vals[std::size_t((k * out.y + j) * out.x + i)] = float(a * (1 - t) + b * t);
      }
  // Round to whole HU when the input was whole (CT), so the volume stays int16.
  bool whole = true;
  for (const DicomSlice& s : slices)
    for (float v : s.pixels)
      if (v != std::nearbyint(v)) { whole = false; break; }
  if (whole)
    for (float& v : vals) v = std::nearbyint(v);
  Volume v = makeVolume(out, rasFromLps(e1 * dx, e2 * dy, e3 * dz, origin), vals, opt.memoryCap, folder);
  std::ostringstream note;
  note.precision(4);
  note << why.str() << ": resampled (bilinear in-plane, linear between slices) onto an orthogonal grid with " << dz
       << " mm slices";
  v.meta()["dicom_tilt"] = note.str();
  v.meta()["dicom_slices"] = std::to_string(nz);
  return v;
}

}  // namespace

Volume readDicom(const fs::path& path, const ReadOptions& opt) {
  const std::string where = path.string();
  std::vector<DicomSlice> slices;
  std::string seriesId;
  DicomFileInfo multiFrame;  // the multi-frame object's details (frames > 1 or functional groups)
  bool isMultiFrame = false;
  auto addFile = [&](const std::string& file) {
    DicomFileInfo info;
    std::vector<DicomSlice> s = readDicomFile(file, opt.memoryCap, true, &info);
    if (info.frames > 1 || !info.geometrySource.empty()) {
      isMultiFrame = true;
      multiFrame = info;
    }
    for (DicomSlice& x : s) slices.push_back(std::move(x));
  };
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    checkDicomElementLengths(path, opt.memoryCap);
    addFile(where);
  } else {
    // GDCM parses every file of the folder to group it; a corrupt element length must be caught first.
    for (const auto& e : fs::directory_iterator(path, ec))
      if (e.is_regular_file(ec)) checkDicomElementLengths(e.path(), opt.memoryCap);
    quietItkOutput();
    auto names = itk::GDCMSeriesFileNames::New();
    std::vector<std::string> uids;
    try {
      // Series details would split on SliceThickness, and the GE tilt series has two thicknesses;
      // we group by SeriesInstanceUID only and check rows, columns and orientation ourselves.
      names->SetUseSeriesDetails(false);
      names->SetDirectory(where);
      uids = names->GetSeriesUIDs();
    } catch (const itk::ExceptionObject& e) {
      throw InputError(where, "DICOM folder", "GDCM could not scan it: " + oneLine(e.GetDescription()));
    }
    if (uids.empty())
      throw InputError(where, "DICOM series", "expected a folder holding at least one DICOM series, found none");
    std::size_t chosen = 0;
    if (uids.size() > 1) {
      if (opt.dicomSeries.empty()) {
        std::ostringstream os;
        os << "expected one series, found " << uids.size() << ":";
        for (std::size_t i = 0; i < uids.size(); ++i) {
          const auto files = names->GetFileNames(uids[i]);
          std::string desc;
          try { desc = files.empty() ? "" : readDicomFile(files.front(), opt.memoryCap, false).front().description; } catch (const Error&) {}
          os << " [" << i << "] " << uids[i] << " (" << files.size() << " files" << (desc.empty() ? "" : ", \"" + desc + "\"") << ")";
          if (i + 1 < uids.size()) os << ";";
        }
        os << "; choose one with --dicom-series INDEX|UID";
        throw InputError(where, "DICOM series", os.str());
      }
      // Exact UID first, then an index ("1" is also the prefix of most UIDs), then a UID prefix.
      bool found = false;
      for (std::size_t i = 0; i < uids.size() && !found; ++i)
        if (uids[i] == opt.dicomSeries) { chosen = i; found = true; }
      if (!found) {
        char* end = nullptr;
        const unsigned long idx = std::strtoul(opt.dicomSeries.c_str(), &end, 10);
        if (end && *end == '\0' && idx < uids.size()) { chosen = idx; found = true; }
      }
      for (std::size_t i = 0; i < uids.size() && !found && opt.dicomSeries.size() >= 8; ++i)
        if (uids[i].rfind(opt.dicomSeries, 0) == 0) { chosen = i; found = true; }
      if (!found)
        throw InputError(where, "--dicom-series", "expected an index 0.." + std::to_string(uids.size() - 1) +
                                                      " or a series UID in the folder, got \"" + opt.dicomSeries + "\"");
    }
    seriesId = uids[chosen];
    for (const std::string& f : names->GetFileNames(seriesId)) addFile(f);
    if (slices.empty()) throw InputError(where, "DICOM series", "expected files in the series, found none");
  }
  int stacks = 1;
  if (isMultiFrame)
    stacks = selectDicomStack(slices, where, opt.frame);
  else if (opt.frame != 0)
    throw InputError(where, "--frame",
                     "expected frame 0 (a series of single-frame slices is one volume), got " + std::to_string(opt.frame));
  Volume v = stackSeries(slices, where, opt);
  v.meta()["format"] = "dicom";
  v.meta()["stored_as"] = "rescaled " + std::string(voxelTypeName(v.type()));
  v.meta()["geometry_source"] = "ImagePositionPatient/ImageOrientationPatient/PixelSpacing";
  if (isMultiFrame) {
    v.meta()["dicom_frames"] = std::to_string(multiFrame.frames);
    v.meta()["geometry_source"] = multiFrame.geometrySource.empty() ? "ImagePositionPatient/ImageOrientationPatient/PixelSpacing"
                                                                    : multiFrame.geometrySource;
    v.meta()["rescale_source"] = multiFrame.rescaleSource;
    v.meta()["frames"] = std::to_string(stacks);
    if (stacks > 1) {
      v.meta()["frame"] = std::to_string(opt.frame);
      v.meta()["dicom_stacks"] = std::to_string(stacks) + " frames share each slice position; volume " + std::to_string(opt.frame) +
                                 " of " + std::to_string(stacks) +
                                 " read (ordered by TemporalPositionIndex, else by frame number; choose with --frame)";
    }
  }
  if (!slices.front().modality.empty()) v.meta()["modality"] = slices.front().modality;
  if (!slices.front().description.empty()) v.meta()["description"] = slices.front().description;
  if (!seriesId.empty()) v.meta()["dicom_series"] = slices.front().seriesUid.empty() ? seriesId : slices.front().seriesUid;
  return v;
}

}  // namespace ll::io::detail
