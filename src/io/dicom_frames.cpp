// One DICOM file as slices, through GDCM (gdcm::ImageReader decodes every transfer syntax GDCM
// has a codec for). We use GDCM directly rather than itk::GDCMImageIO because ITK gives one
// origin and one spacing for the whole file: a multi-frame object's frames each carry their own
// position, orientation and rescale (functional groups, RT Dose's GridFrameOffsetVector), and
// ITK would silently assume even, parallel frames. Only the geometry fields are parsed here;
// GDCM does the parsing of the file, the decoding and the legacy single-frame geometry.
#include "io/dicom_frames.hpp"

#include <gdcmDataSet.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPixelFormat.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <gdcmWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/file_type.hpp"

namespace ll::io::detail {

namespace {

const gdcm::Tag kPixelData(0x7fe0, 0x0010);
const gdcm::Tag kShared(0x5200, 0x9229), kPerFrame(0x5200, 0x9230);
const gdcm::Tag kPlanePosition(0x0020, 0x9113), kPlaneOrientation(0x0020, 0x9116),
    kPixelMeasures(0x0028, 0x9110), kPixelValueTransformation(0x0028, 0x9145), kFrameContent(0x0020, 0x9111);
const gdcm::Tag kIpp(0x0020, 0x0032), kIop(0x0020, 0x0037), kPixelSpacing(0x0028, 0x0030),
    kSliceThickness(0x0018, 0x0050);
const gdcm::Tag kRescaleIntercept(0x0028, 0x1052), kRescaleSlope(0x0028, 0x1053),
    kDoseGridScaling(0x3004, 0x000e);
const gdcm::Tag kGridFrameOffsets(0x3004, 0x000c), kTemporalPositionIndex(0x0020, 0x9128);
const gdcm::Tag kSopClass(0x0008, 0x0016), kNumberOfFrames(0x0028, 0x0008);
const char* const kRtDoseStorage = "1.2.840.10008.5.1.4.1.1.481.2";
const gdcm::Tag kModality(0x0008, 0x0060), kSeriesDescription(0x0008, 0x103e), kSeriesUid(0x0020, 0x000e);

// GDCM writes its warnings ("Incomplete Pixel Data found, use file at own risk") to stderr; we
// report what matters as InputErrors instead. GDCM's trace switches are process-wide.
void quietGdcm() {
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetDebug(false);
  gdcm::Trace::SetError(false);
}

std::string textOf(const gdcm::DataSet& ds, const gdcm::Tag& t) {
  if (!ds.FindDataElement(t)) return {};
  const gdcm::ByteValue* bv = ds.GetDataElement(t).GetByteValue();
  if (!bv || !bv->GetPointer()) return {};
  std::string s(bv->GetPointer(), bv->GetLength());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  return s.substr(b);
}

// A DS/IS value (text in every transfer syntax) as numbers; empty when the element is absent.
std::vector<double> numbersOf(const gdcm::DataSet& ds, const gdcm::Tag& t, const std::string& file,
                              const std::string& field) {
  const std::string s = textOf(ds, t);
  std::vector<double> out;
  if (s.empty()) return out;
  std::size_t b = 0;
  while (b <= s.size()) {
    std::size_t e = s.find('\\', b);
    if (e == std::string::npos) e = s.size();
    const std::string one = s.substr(b, e - b);
    char* end = nullptr;
    const double v = std::strtod(one.c_str(), &end);
    while (end && *end == ' ') ++end;
    if (one.empty() || !end || *end != '\0' || !std::isfinite(v))
      throw InputError(file, field, "expected numbers separated by '\\', got \"" + s + "\"");
    out.push_back(v);
    b = e + 1;
  }
  return out;
}

std::vector<double> numbersOf(const gdcm::DataSet& ds, const gdcm::Tag& t, const std::string& file,
                              const std::string& field, std::size_t count) {
  std::vector<double> v = numbersOf(ds, t, file, field);
  if (!v.empty() && v.size() != count)
    throw InputError(file, field,
                     "expected " + std::to_string(count) + " values, got " + std::to_string(v.size()));
  return v;
}

gdcm::SmartPointer<gdcm::SequenceOfItems> sequenceOf(const gdcm::DataSet& ds, const gdcm::Tag& t) {
  if (!ds.FindDataElement(t)) return nullptr;
  return ds.GetDataElement(t).GetValueAsSQ();
}

// The Shared and Per-frame Functional Groups of an enhanced object: each macro is looked up in
// the frame's item first, then in the shared item, as PS3.3 C.7.6.16 says. An empty sequence is
// refused here: GDCM's own geometry code asserts (aborts the process) on one.
class FunctionalGroups {
 public:
  FunctionalGroups(const gdcm::DataSet& ds, std::int64_t frames, const std::string& file) : file_(file) {
    shared_ = sequenceOf(ds, kShared);
    perFrame_ = sequenceOf(ds, kPerFrame);
    if (ds.FindDataElement(kShared) && (!shared_ || shared_->GetNumberOfItems() < 1))
      throw InputError(file, "SharedFunctionalGroupsSequence", "expected one item, got an empty sequence");
    if (!perFrame_ || std::int64_t(perFrame_->GetNumberOfItems()) != frames)
      throw InputError(
          file, "PerFrameFunctionalGroupsSequence",
          "expected one item per frame (" + std::to_string(frames) + "), got " +
              std::to_string(perFrame_ ? std::uint64_t(perFrame_->GetNumberOfItems()) : std::uint64_t(0)));
  }
  // The first item of macro sequence `macro` for frame f (0-based), or null when neither group has it.
  const gdcm::DataSet* find(std::int64_t f, const gdcm::Tag& macro, const char* name) {
    const gdcm::DataSet* groups[2] = {
        &perFrame_->GetItem(gdcm::SequenceOfItems::SizeType(f + 1)).GetNestedDataSet(),
        shared_ ? &shared_->GetItem(1).GetNestedDataSet() : nullptr};
    for (int g = 0; g < 2; ++g) {
      if (!groups[g] || !groups[g]->FindDataElement(macro)) continue;
      auto sq = sequenceOf(*groups[g], macro);
      if (!sq || sq->GetNumberOfItems() < 1)
        throw InputError(file_, name,
                         "expected one item, got an empty sequence (" +
                             (g == 0 ? "frame " + std::to_string(f) : std::string("shared")) + ")");
      keep_.push_back(sq);  // GetValueAsSQ may return a sequence parsed on demand: keep it alive
      return &sq->GetItem(1).GetNestedDataSet();
    }
    return nullptr;
  }

 private:
  std::string file_;
  gdcm::SmartPointer<gdcm::SequenceOfItems> shared_, perFrame_;
  std::vector<gdcm::SmartPointer<gdcm::SequenceOfItems>> keep_;
};

// Per-frame geometry, rescale and stack key of an enhanced object into slices (sized to the
// frame count); returns whether any frame had a PixelValueTransformationSequence. Runs on the
// header pass, before GDCM's image reader, which aborts on some broken functional groups.
bool parseEnhancedFrames(const gdcm::DataSet& ds, const std::string& file, bool bigEndian,
                         std::vector<DicomSlice>& slices, std::vector<double>& slope,
                         std::vector<double>& intercept) {
  const std::int64_t frames = std::int64_t(slices.size());
  FunctionalGroups fg(ds, frames, file);
  bool anyRescale = false;
  for (std::int64_t k = 0; k < frames; ++k) {
    DicomSlice& s = slices[std::size_t(k)];
    const std::string at = " (frame " + std::to_string(k) + ")";
    const gdcm::DataSet* pos = fg.find(k, kPlanePosition, "PlanePositionSequence");
    const std::vector<double> ipp =
        pos ? numbersOf(*pos, kIpp, file, "ImagePositionPatient", 3) : std::vector<double>{};
    if (ipp.empty())
      throw InputError(file, "PlanePositionSequence",
                       "expected ImagePositionPatient in the per-frame or shared functional groups" + at);
    s.ipp = {ipp[0], ipp[1], ipp[2]};
    const gdcm::DataSet* ori = fg.find(k, kPlaneOrientation, "PlaneOrientationSequence");
    const std::vector<double> iop =
        ori ? numbersOf(*ori, kIop, file, "ImageOrientationPatient", 6) : std::vector<double>{};
    if (iop.empty())
      throw InputError(file, "PlaneOrientationSequence",
                       "expected ImageOrientationPatient in the per-frame or shared functional groups" + at);
    s.row = normalize(Vec3{iop[0], iop[1], iop[2]});
    s.col = normalize(Vec3{iop[3], iop[4], iop[5]});
    if (!(length(cross(s.row, s.col)) > 0.5))
      throw InputError(file, "ImageOrientationPatient", "expected two perpendicular unit vectors" + at);
    s.dx = s.dy = s.thickness = 1.0;
    if (const gdcm::DataSet* meas = fg.find(k, kPixelMeasures, "PixelMeasuresSequence")) {
      const std::vector<double> ps = numbersOf(*meas, kPixelSpacing, file, "PixelSpacing", 2);
      if (!ps.empty()) {
        s.dy = ps[0];  // PixelSpacing is (between rows, between columns)
        s.dx = ps[1];
      }
      const std::vector<double> th = numbersOf(*meas, kSliceThickness, file, "SliceThickness", 1);
      if (!th.empty() && th[0] > 0) s.thickness = th[0];
    }
    checkSpacing({s.dx, s.dy, 1.0}, file, "PixelSpacing");
    if (const gdcm::DataSet* pvt =
            fg.find(k, kPixelValueTransformation, "PixelValueTransformationSequence")) {
      const std::vector<double> rs = numbersOf(*pvt, kRescaleSlope, file, "RescaleSlope", 1);
      const std::vector<double> ri = numbersOf(*pvt, kRescaleIntercept, file, "RescaleIntercept", 1);
      if (!rs.empty()) slope[std::size_t(k)] = rs[0];
      if (!ri.empty()) intercept[std::size_t(k)] = ri[0];
      anyRescale = anyRescale || !rs.empty() || !ri.empty();
    }
    s.frameIndex = k;
    s.stackKey = double(k);
    if (const gdcm::DataSet* fc = fg.find(k, kFrameContent, "FrameContentSequence")) {
      // TemporalPositionIndex is UL (binary); read it only from a little-endian value.
      if (fc->FindDataElement(kTemporalPositionIndex)) {
        const gdcm::ByteValue* bv = fc->GetDataElement(kTemporalPositionIndex).GetByteValue();
        if (bv && bv->GetLength() == 4 && !bigEndian) {
          std::uint32_t t = 0;
          std::memcpy(&t, bv->GetPointer(), 4);
          s.stackKey = double(t) * 1e9 + double(k);
        }
      }
    }
  }
  return anyRescale;
}

bool gdcmToFileType(const gdcm::PixelFormat& pf, FileType& out) {
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8:
      out = FileType::UInt8;
      return true;
    case gdcm::PixelFormat::INT8:
      out = FileType::Int8;
      return true;
    case gdcm::PixelFormat::UINT16:
      out = FileType::UInt16;
      return true;
    case gdcm::PixelFormat::INT16:
      out = FileType::Int16;
      return true;
    case gdcm::PixelFormat::UINT32:
      out = FileType::UInt32;
      return true;
    case gdcm::PixelFormat::INT32:
      out = FileType::Int32;
      return true;
    case gdcm::PixelFormat::UINT64:
      out = FileType::UInt64;
      return true;
    case gdcm::PixelFormat::INT64:
      out = FileType::Int64;
      return true;
    case gdcm::PixelFormat::FLOAT32:
      out = FileType::Float32;
      return true;
    case gdcm::PixelFormat::FLOAT64:
      out = FileType::Float64;
      return true;
    default:
      return false;
  }
}

// What a header-only pass over the file (everything up to PixelData's value) tells.
struct HeaderPass {
  std::unique_ptr<gdcm::Reader> reader;  // its File holds every element before PixelData
  bool ok = false;
  std::uint64_t pixelValueOffset = 0;  // file offset of PixelData's value (not for deflated files)
  std::uint64_t fileSize = 0;
  bool rtDoseWithoutFrameCount = false;
};

HeaderPass readHeader(const std::string& file) {
  HeaderPass h;
  h.reader = std::make_unique<gdcm::Reader>();
  gdcm::Reader& r = *h.reader;
  r.SetFileName(file.c_str());
  // With PixelData both the stop tag and a skipped tag, GDCM stops right after its header.
  if (!r.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData})) {
    h.reader.reset();
    return h;
  }
  std::error_code ec;
  h.fileSize = std::filesystem::file_size(file, ec);
  h.pixelValueOffset = r.GetStreamCurrentPosition();
  h.ok = !ec && h.pixelValueOffset <= h.fileSize;
  const gdcm::DataSet& ds = r.GetFile().GetDataSet();
  h.rtDoseWithoutFrameCount = textOf(ds, kSopClass) == kRtDoseStorage &&
                              ds.FindDataElement(kGridFrameOffsets) && !ds.FindDataElement(kNumberOfFrames);
  return h;
}

// The frames of an enhanced object as the header pass gives them (none for other objects).
struct EnhancedFrames {
  std::vector<DicomSlice> slices;
  std::vector<double> slope, intercept;
  bool anyRescale = false;
};

EnhancedFrames enhancedFromHeader(const gdcm::File& hf, const std::string& file) {
  EnhancedFrames e;
  const gdcm::DataSet& ds = hf.GetDataSet();
  if (!ds.FindDataElement(kPerFrame)) return e;
  const std::vector<double> nf = numbersOf(ds, kNumberOfFrames, file, "NumberOfFrames", 1);
  const double n = nf.empty() ? 1.0 : nf[0];
  if (!(n >= 1 && n <= 1e7 && n == std::floor(n)))
    throw InputError(file, "NumberOfFrames", "expected a whole number 1..10000000, got " + std::to_string(n));
  // The items are in memory already, so their count bounds what the frame records take.
  const auto items = sequenceOf(ds, kPerFrame);
  if (!items || double(items->GetNumberOfItems()) != n)
    throw InputError(file, "PerFrameFunctionalGroupsSequence",
                     "expected one item per frame (" + std::to_string(std::int64_t(n)) + "), got " +
                         std::to_string(items ? std::uint64_t(items->GetNumberOfItems()) : std::uint64_t(0)));
  e.slices.resize(std::size_t(n));
  e.slope.assign(std::size_t(n), 1.0);
  e.intercept.assign(std::size_t(n), 0.0);
  e.anyRescale = parseEnhancedFrames(
      ds, file, hf.GetHeader().GetDataSetTransferSyntax() == gdcm::TransferSyntax::ExplicitVRBigEndian,
      e.slices, e.slope, e.intercept);
  return e;
}

// GDCM pads a PixelData value cut short by the end of the file up to its stated length (with a
// warning only), so the bytes the file really holds come from the header pass: file size minus
// the value's offset (deflated files: the inflated length GDCM read).
void checkPixelDataLength(const gdcm::File& f, const gdcm::Image& img, const HeaderPass& head,
                          const std::string& file, std::int64_t nx, std::int64_t ny, std::int64_t frames) {
  const gdcm::TransferSyntax& ts = f.GetHeader().GetDataSetTransferSyntax();
  const gdcm::DataSet& ds = f.GetDataSet();
  if (ts.IsEncapsulated() || !ds.FindDataElement(kPixelData)) return;  // compressed: the codec reports
  const gdcm::PixelFormat& pf = img.GetPixelFormat();
  const std::uint64_t bits = std::uint64_t(nx) * std::uint64_t(ny) * std::uint64_t(frames) *
                             pf.GetSamplesPerPixel() * pf.GetBitsAllocated();
  const std::uint64_t expected = (bits + 7) / 8;
  const gdcm::ByteValue* bv = ds.GetDataElement(kPixelData).GetByteValue();
  std::uint64_t actual = bv ? std::uint64_t(bv->GetLength()) : 0;
  if (ts != gdcm::TransferSyntax::DeflatedExplicitVRLittleEndian && head.ok)
    actual = std::min<std::uint64_t>(actual, head.fileSize - head.pixelValueOffset);
  if (actual < expected) {
    std::ostringstream os;
    os << "expected " << expected << " bytes (Rows " << ny << " x Columns " << nx << " x NumberOfFrames "
       << frames << " x SamplesPerPixel " << pf.GetSamplesPerPixel() << " x BitsAllocated "
       << pf.GetBitsAllocated() << " / 8), got " << actual << " (" << (expected - actual)
       << " bytes short: a truncated file)";
    throw InputError(file, "PixelData", os.str());
  }
}

Vec3 vec3(const double* p) { return {p[0], p[1], p[2]}; }

}  // namespace

std::vector<DicomSlice> readDicomFile(const std::string& file, std::uint64_t memoryCap, bool wantPixels,
                                      DicomFileInfo* info) {
  quietGdcm();
  const HeaderPass head = readHeader(file);
  // Enhanced objects: per-frame geometry from the header pass, before GDCM's image reader sees
  // (and possibly aborts on) broken functional groups.
  const EnhancedFrames enh =
      head.reader ? enhancedFromHeader(head.reader->GetFile(), file) : EnhancedFrames{};
  gdcm::ImageReader reader;
  std::stringstream patched;
  if (head.rtDoseWithoutFrameCount) {
    // GDCM 3.0 asserts (aborts) on an RT Dose object with a GridFrameOffsetVector but no
    // NumberOfFrames (pydicom's rtdose_1frame.dcm); such a file holds one frame: say so in a
    // copy in memory and read that.
    gdcm::Reader all;
    all.SetFileName(file.c_str());
    bool written = false;
    if (all.Read()) {
      gdcm::DataElement nf(kNumberOfFrames);
      nf.SetVR(gdcm::VR::IS);
      nf.SetByteValue("1 ", 2);
      all.GetFile().GetDataSet().Insert(nf);
      gdcm::Writer w;
      w.SetStream(patched);
      w.SetFile(all.GetFile());
      written = w.Write();
    }
    if (!written)
      throw InputError(file, "NumberOfFrames",
                       "expected NumberOfFrames in an RT Dose object with a GridFrameOffsetVector");
    reader.SetStream(patched);
  } else {
    reader.SetFileName(file.c_str());
  }
  if (!reader.Read())
    throw InputError(file, "DICOM header",
                     "expected a DICOM image GDCM can read (the file is not DICOM, holds no image, or its "
                     "header is broken)");
  const gdcm::File& f = reader.GetFile();
  const gdcm::DataSet& ds = f.GetDataSet();
  const gdcm::Image& img = reader.GetImage();
  const gdcm::PixelFormat& pf = img.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw InputError(file, "SamplesPerPixel",
                     "expected 1 (greyscale), got " + std::to_string(pf.GetSamplesPerPixel()));
  FileType ft;
  if (!gdcmToFileType(pf, ft))
    throw InputError(file, "BitsAllocated",
                     "expected 8/16/32/64-bit integer or float pixels, got " +
                         std::to_string(pf.GetBitsAllocated()) + "-bit");
  const unsigned* d = img.GetDimensions();
  const std::int64_t nx = d[0], ny = img.GetNumberOfDimensions() > 1 ? d[1] : 1;
  const std::int64_t frames = img.GetNumberOfDimensions() > 2 ? d[2] : 1;
  if (nx < 1 || ny < 1 || frames < 1) throw InputError(file, "Rows/Columns", "expected at least one pixel");
  // Before anything allocates: the decoded frames, their float copies and one slice record each
  // must fit the memory cap, and uncompressed pixel data must be all there.
  const std::uint64_t perFrameBytes =
      std::uint64_t(nx) * std::uint64_t(ny) * (fileTypeSize(ft) + sizeof(float)) + sizeof(DicomSlice);
  if (std::uint64_t(frames) > memoryCap / perFrameBytes)
    throw InputError(file, "Rows/Columns/NumberOfFrames",
                     "expected pixel data under the memory cap (" + std::to_string(memoryCap) +
                         " bytes), got " + std::to_string(frames) + " frames of " + std::to_string(nx) +
                         " x " + std::to_string(ny));
  checkPixelDataLength(f, img, head, file, nx, ny, frames);

  DicomSlice base;
  base.file = file;
  base.nx = nx;
  base.ny = ny;
  base.modality = textOf(ds, kModality);
  base.description = textOf(ds, kSeriesDescription);
  base.seriesUid = textOf(ds, kSeriesUid);
  // Legacy geometry as GDCM reads it (IPP/IOP/PixelSpacing, or what the IOD has instead).
  base.ipp = vec3(img.GetOrigin());
  const double* dc = img.GetDirectionCosines();
  base.row = vec3(dc);
  base.col = vec3(dc + 3);
  base.dx = img.GetSpacing(0);
  base.dy = img.GetSpacing(1);
  base.thickness = img.GetSpacing(2);

  std::vector<DicomSlice> slices(std::size_t(frames), base);
  std::vector<double> slope(std::size_t(frames), 1.0), intercept(std::size_t(frames), 0.0);
  DicomFileInfo fi;
  fi.frames = frames;
  const bool enhanced = !enh.slices.empty();
  const std::vector<double> legacySlope = numbersOf(ds, kRescaleSlope, file, "RescaleSlope", 1);
  const std::vector<double> legacyIntercept = numbersOf(ds, kRescaleIntercept, file, "RescaleIntercept", 1);
  const std::vector<double> doseScaling = numbersOf(ds, kDoseGridScaling, file, "DoseGridScaling", 1);
  // Legacy rescale (read here, not through GDCM, which applies it only for some SOP classes).
  const double s0 = !legacySlope.empty() ? legacySlope[0] : !doseScaling.empty() ? doseScaling[0] : 1.0;
  const double b0 = !legacyIntercept.empty() ? legacyIntercept[0] : 0.0;
  std::fill(slope.begin(), slope.end(), s0);
  std::fill(intercept.begin(), intercept.end(), b0);
  fi.rescaleSource = !legacySlope.empty() || !legacyIntercept.empty() ? "RescaleSlope/RescaleIntercept"
                     : !doseScaling.empty()                           ? "DoseGridScaling"
                                                                      : "none";

  if (enhanced) {
    if (std::int64_t(enh.slices.size()) != frames)
      throw InputError(file, "NumberOfFrames",
                       "expected " + std::to_string(enh.slices.size()) +
                           " frames as the header says, GDCM finds " + std::to_string(frames));
    for (std::int64_t k = 0; k < frames; ++k) {
      DicomSlice& s = slices[std::size_t(k)];
      const DicomSlice& e = enh.slices[std::size_t(k)];
      s.ipp = e.ipp;
      s.row = e.row;
      s.col = e.col;
      s.dx = e.dx;
      s.dy = e.dy;
      s.thickness = e.thickness;
      s.frameIndex = e.frameIndex;
      s.stackKey = e.stackKey;
    }
    slope = enh.slope;
    intercept = enh.intercept;
    fi.geometrySource =
        "functional groups (PlanePositionSequence, PlaneOrientationSequence, PixelMeasuresSequence per "
        "frame)";
    if (enh.anyRescale) fi.rescaleSource = "PixelValueTransformationSequence per frame";
  } else {
    checkSpacing({base.dx, base.dy, base.thickness > 0 ? base.thickness : 1.0}, file, "PixelSpacing");
    if (frames > 1) {
      const Vec3 n = normalize(cross(base.row, base.col));
      const std::vector<double> off = numbersOf(ds, kGridFrameOffsets, file, "GridFrameOffsetVector");
      if (!off.empty()) {
        if (std::int64_t(off.size()) < frames)
          throw InputError(file, "GridFrameOffsetVector",
                           "expected " + std::to_string(frames) + " offsets (one per frame), got " +
                               std::to_string(off.size()));
        // PS3.3 C.8.8.3.2: a first offset of 0 means offsets along the normal from the first
        // frame; otherwise they are z coordinates, which is defined for axial frames only.
        const bool relative = off[0] == 0;
        if (!relative && (length(base.row - Vec3{1, 0, 0}) > 1e-4 || length(base.col - Vec3{0, 1, 0}) > 1e-4))
          throw InputError(file, "GridFrameOffsetVector",
                           "expected a first offset of 0 (relative offsets) for non-axial frames, got " +
                               std::to_string(off[0]));
        for (std::int64_t k = 0; k < frames; ++k)
          slices[std::size_t(k)].ipp =
              base.ipp + n * (relative ? off[std::size_t(k)] : off[std::size_t(k)] - base.ipp.z);
        fi.geometrySource = "ImagePositionPatient/ImageOrientationPatient + GridFrameOffsetVector";
      } else {
        const double dz = base.thickness > 0 ? base.thickness : 1.0;
        for (std::int64_t k = 0; k < frames; ++k)
          slices[std::size_t(k)].ipp = base.ipp + n * (dz * double(k));
        std::ostringstream os;
        os << "ImagePositionPatient + frame x " << dz << " mm (the file has no per-frame geometry)";
        fi.geometrySource = os.str();
      }
      for (std::int64_t k = 0; k < frames; ++k) {
        slices[std::size_t(k)].frameIndex = k;
        slices[std::size_t(k)].stackKey = double(k);
      }
    }
  }
  if (info) *info = fi;
  if (!wantPixels) return slices;

  const std::uint64_t perFrame = std::uint64_t(nx) * std::uint64_t(ny);
  const std::uint64_t bufLen = img.GetBufferLength();
  if (bufLen != perFrame * std::uint64_t(frames) * fileTypeSize(ft))
    throw InputError(file, "PixelData",
                     "expected " + std::to_string(perFrame * std::uint64_t(frames) * fileTypeSize(ft)) +
                         " decoded bytes, GDCM gives " + std::to_string(bufLen));
  if (bufLen + perFrame * std::uint64_t(frames) * sizeof(float) > memoryCap)
    throw InputError(file, "Rows/Columns/NumberOfFrames",
                     "expected pixel data under the memory cap (" + std::to_string(memoryCap) + " bytes)");
  std::vector<char> buf(bufLen);
  if (!img.GetBuffer(buf.data()))
    throw InputError(file, "PixelData",
                     "GDCM could not decode it (transfer syntax " +
                         std::string(f.GetHeader().GetDataSetTransferSyntax().GetString()) + ")");
  // GDCM swaps a big-endian OW value in 16-bit words and leaves 32-bit pixels with their halves
  // exchanged (pydicom's rtdose_expb.dcm reads 0xb388000f for 0x000fb388): put them back.
  const gdcm::DataElement& pixelData = ds.GetDataElement(kPixelData);
  if (f.GetHeader().GetDataSetTransferSyntax() == gdcm::TransferSyntax::ExplicitVRBigEndian &&
      pf.GetBitsAllocated() == 32 && pixelData.GetVR() == gdcm::VR::OW)
    for (std::size_t n = 0; n + 4 <= buf.size(); n += 4) {
      std::swap(buf[n], buf[n + 2]);
      std::swap(buf[n + 1], buf[n + 3]);
    }
  // A JPEG 2000 stream may call itself unsigned where the header says signed with fewer bits
  // stored than allocated (pydicom's J2K_pixelrep_mismatch.dcm: a 13-bit signed CT); GDCM then
  // returns the 13-bit pattern unextended (air at 6192 instead of -2000). The header rules
  // (PS3.5 A.4.4; pydicom corrects the same way): sign-extend from BitsStored.
  const std::string tsUid = f.GetHeader().GetDataSetTransferSyntax().GetString();
  const unsigned bitsStored = pf.GetBitsStored();
  if ((tsUid == "1.2.840.10008.1.2.4.90" || tsUid == "1.2.840.10008.1.2.4.91") &&
      pf.GetPixelRepresentation() == 1 && bitsStored > 0 && bitsStored < pf.GetBitsAllocated() &&
      (ft == FileType::Int16 || ft == FileType::Int32)) {
    const auto extend = [&](auto zero) {
      using T = decltype(zero);
      const std::int64_t mask = (std::int64_t(1) << bitsStored) - 1, sign = std::int64_t(1)
                                                                            << (bitsStored - 1);
      for (std::size_t n = 0; n + sizeof(T) <= buf.size(); n += sizeof(T)) {
        T t;
        std::memcpy(&t, buf.data() + n, sizeof(T));
        std::int64_t v = std::int64_t(t) & mask;
        if (v & sign) v -= mask + 1;
        t = T(v);
        std::memcpy(buf.data() + n, &t, sizeof(T));
      }
    };
    if (ft == FileType::Int16)
      extend(std::int16_t(0));
    else
      extend(std::int32_t(0));
  }
  const std::size_t bytesPerFrame = std::size_t(perFrame * fileTypeSize(ft));
  for (std::int64_t k = 0; k < frames; ++k) {
    DicomSlice& s = slices[std::size_t(k)];
    s.pixels.resize(std::size_t(perFrame));
    convertBuffer(buf.data() + std::size_t(k) * bytesPerFrame, ft, s.pixels.data(), VoxelType::Float32,
                  std::size_t(perFrame), false);
    const double a = slope[std::size_t(k)], b = intercept[std::size_t(k)];
    if (a != 1.0 || b != 0.0)
      for (float& v : s.pixels) v = float(double(v) * a + b);
  }
  return slices;
}

int selectDicomStack(std::vector<DicomSlice>& slices, const std::string& where, int frame) {
  if (frame < 0)
    throw InputError(where, "--frame", "expected a frame index >= 0, got " + std::to_string(frame));
  if (slices.empty()) return 1;
  const Vec3 n = normalize(cross(slices.front().row, slices.front().col));
  std::vector<std::size_t> order(slices.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::vector<double> pos(slices.size());
  for (std::size_t i = 0; i < slices.size(); ++i) pos[i] = dot(slices[i].ipp, n);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pos[a] < pos[b]; });
  // Frames within 0.01 mm of each other along the normal share a position.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i : order) {
    if (groups.empty() || pos[i] - pos[groups.back().front()] > 0.01) groups.emplace_back();
    groups.back().push_back(i);
  }
  std::size_t lo = slices.size(), hi = 0;
  for (const auto& g : groups) {
    lo = std::min(lo, g.size());
    hi = std::max(hi, g.size());
  }
  if (lo != hi)
    throw InputError(
        where, "ImagePositionPatient",
        "expected the same number of frames at every slice position (stacks of equal size), got " +
            std::to_string(lo) + " to " + std::to_string(hi));
  const int stacks = int(hi);
  if (frame >= stacks)
    throw InputError(where, "--frame",
                     "expected a frame 0.." + std::to_string(stacks - 1) + " (the object holds " +
                         std::to_string(stacks) + (stacks == 1 ? " volume" : " volumes") + "), got " +
                         std::to_string(frame));
  if (stacks == 1) return 1;
  std::vector<DicomSlice> kept;
  kept.reserve(groups.size());
  for (auto& g : groups) {
    std::stable_sort(g.begin(), g.end(), [&](std::size_t a, std::size_t b) {
      if (slices[a].stackKey != slices[b].stackKey) return slices[a].stackKey < slices[b].stackKey;
      return slices[a].file < slices[b].file;
    });
    kept.push_back(std::move(slices[g[std::size_t(frame)]]));
  }
  slices = std::move(kept);
  return stacks;
}

}  // namespace ll::io::detail
