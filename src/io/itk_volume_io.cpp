// The only translation unit (with dicom_series.cpp) that includes ITK: its headers are heavy.
#include "io/itk_volume_io.hpp"

#include <itkGDCMImageIO.h>
#include <itkMetaImageIO.h>
#include <itkNrrdImageIO.h>
#include <itkOutputWindow.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/itk_support.hpp"

namespace ll::io::detail {

namespace fs = std::filesystem;

bool itkComponentToFileType(itk::IOComponentEnum c, FileType& out) {
  using C = itk::IOComponentEnum;
  switch (c) {
    case C::UCHAR: out = FileType::UInt8; return true;
    case C::CHAR: out = FileType::Int8; return true;
    case C::SHORT: out = FileType::Int16; return true;
    case C::USHORT: out = FileType::UInt16; return true;
    case C::INT: out = FileType::Int32; return true;
    case C::UINT: out = FileType::UInt32; return true;
    case C::LONG: out = sizeof(long) == 8 ? FileType::Int64 : FileType::Int32; return true;
    case C::ULONG: out = sizeof(long) == 8 ? FileType::UInt64 : FileType::UInt32; return true;
    case C::LONGLONG: out = FileType::Int64; return true;
    case C::ULONGLONG: out = FileType::UInt64; return true;
    case C::FLOAT: out = FileType::Float32; return true;
    case C::DOUBLE: out = FileType::Float64; return true;
    default: return false;
  }
}

void quietItkOutput() {
  // ITK prints warnings (e.g. about a MetaImage header) through its process-wide output
  // window; we report problems as typed errors instead, so it is silenced once.
  static const bool done = [] {
    itk::OutputWindow::SetInstance(QuietOutputWindow::New());
    itk::Object::GlobalWarningDisplayOff();
    return true;
  }();
  (void)done;
}

Mat4 rasFromItk(const itk::ImageIOBase& io, unsigned nd) {
  // worldLPS = origin + D * diag(spacing) * index; RAS = diag(-1,-1,1) * LPS.
  Mat4 m = Mat4::identity();
  for (unsigned c = 0; c < 3; ++c) {
    const double sp = c < nd ? io.GetSpacing(c) : 1.0;
    std::vector<double> dir = c < nd ? io.GetDirection(c) : std::vector<double>{};
    for (unsigned r = 0; r < 3; ++r) {
      double v = (r < dir.size()) ? dir[r] : (r == c ? 1.0 : 0.0);
      m.m[r][c] = v * sp;
    }
  }
  for (unsigned r = 0; r < 3; ++r) m.m[r][3] = r < nd ? io.GetOrigin(r) : 0.0;
  for (int c = 0; c < 4; ++c) {
    m.m[0][c] = -m.m[0][c];
    m.m[1][c] = -m.m[1][c];
  }
  return m;
}

static itk::ImageIOBase::Pointer makeIo(ItkFormat f) {
  switch (f) {
    case ItkFormat::Nrrd: return itk::NrrdImageIO::New().GetPointer();
    case ItkFormat::Meta: return itk::MetaImageIO::New().GetPointer();
    case ItkFormat::Dicom: return itk::GDCMImageIO::New().GetPointer();
  }
  return nullptr;
}

ItkRead readWithItk(const fs::path& path, ItkFormat format, std::uint64_t memoryCap, int frame) {
  quietItkOutput();
  const std::string file = path.string();
  itk::ImageIOBase::Pointer io = makeIo(format);
  try {
    io->SetFileName(file);
    if (!io->CanReadFile(file.c_str()))
      throw InputError(file, "format", "expected a readable " + std::string(io->GetNameOfClass()) + " file");
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(file, "header", std::string("ITK could not read it: ") + oneLine(e.GetDescription()));
  }
  const unsigned nd = io->GetNumberOfDimensions();
  if (nd < 2 || nd > 4)
    throw InputError(file, "dimensions", "expected a 2-D, 3-D or 4-D image, got " + std::to_string(nd) + "-D");
  const std::int64_t frames = nd == 4 ? std::int64_t(io->GetDimensions(3)) : 1;
  checkFrame(frame, frames, file);
  if (io->GetNumberOfComponents() != 1)
    throw InputError(file, "components", "expected scalar voxels (1 component), got " + std::to_string(io->GetNumberOfComponents()));
  FileType ft;
  if (!itkComponentToFileType(io->GetComponentType(), ft))
    throw InputError(file, "voxel type", "expected an integer or float scalar type, got " +
                                             std::string(itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType())));
  Dims dims{std::int64_t(io->GetDimensions(0)), std::int64_t(io->GetDimensions(1)),
            nd >= 3 ? std::int64_t(io->GetDimensions(2)) : 1};
  // Refuse before anything allocates: the file type's buffer and the Volume's both count.
  VoxelType native;
  const bool isNat = isNative(ft, &native);
  checkVolumeSize(dims, isNat ? native : VoxelType::Float32, memoryCap, file);
  const std::uint64_t frameBytes = std::uint64_t(dims.count()) * fileTypeSize(ft);
  // A 4-D image is read whole and the frame copied out (ImageIO regions are not streamed for
  // every format), so all frames count against the cap.
  const bool whole = nd == 4 || !isNat;
  const std::uint64_t fileBytes = frameBytes * std::uint64_t(frames);
  if (whole && (frameBytes != 0 && std::uint64_t(frames) > std::numeric_limits<std::uint64_t>::max() / frameBytes))
    throw InputError(file, "dims", "expected dims x frames x type to fit in 64 bits");
  if (whole && fileBytes > memoryCap)
    throw InputError(file, "dims", "the file's " + fileTypeName(ft) + " buffer of " + std::to_string(fileBytes) +
                                       " bytes is over the memory cap of " + std::to_string(memoryCap) + " bytes");
  Mat4 wfv = rasFromItk(*io, nd);
  ItkRead out;
  out.fileType = fileTypeName(ft);
  out.frames = nd == 4 ? frames : 0;
  try {
    itk::ImageIORegion region(nd);
    for (unsigned i = 0; i < nd; ++i) {
      region.SetIndex(i, 0);
      region.SetSize(i, io->GetDimensions(i));
    }
    io->SetIORegion(region);
    if (!whole) {
      out.volume = Volume(dims, native, wfv, memoryCap);
      io->Read(out.volume.data());
    } else {
      std::vector<unsigned char> buf(fileBytes);
      io->Read(buf.data());
      const unsigned char* f = buf.data() + std::uint64_t(frame) * frameBytes;
      const VoxelType vt = isNat ? native : chooseVolumeType(ft, f, std::size_t(dims.count()));
      out.volume = Volume(dims, vt, wfv, memoryCap);
      convertBuffer(f, ft, out.volume.data(), vt, std::size_t(dims.count()), false);
    }
  } catch (const itk::ExceptionObject& e) {
    throw InputError(file, "voxel data", std::string("ITK could not read it: ") + oneLine(e.GetDescription()));
  }
  return out;
}

void writeWithItk(const Volume& v, const fs::path& path, ItkFormat format) {
  quietItkOutput();
  itk::ImageIOBase::Pointer io = makeIo(format);
  const Mat4& m = v.worldFromVoxel();
  io->SetNumberOfDimensions(3);
  const Vec3 sp = v.spacing();
  for (unsigned c = 0; c < 3; ++c) {
    io->SetDimensions(c, itk::SizeValueType(v.dims()[int(c)]));
    io->SetSpacing(c, sp[int(c)]);
    std::vector<double> dir(3);
    for (unsigned r = 0; r < 3; ++r) dir[r] = (r < 2 ? -1.0 : 1.0) * m.m[r][c] / sp[int(c)];
    io->SetDirection(c, dir);
    io->SetOrigin(c, (c < 2 ? -1.0 : 1.0) * m.m[c][3]);
  }
  io->SetPixelType(itk::IOPixelEnum::SCALAR);
  using C = itk::IOComponentEnum;
  C comp = C::UCHAR;
  switch (v.type()) {
    case VoxelType::UInt8: comp = C::UCHAR; break;
    case VoxelType::Int16: comp = C::SHORT; break;
    case VoxelType::UInt16: comp = C::USHORT; break;
    case VoxelType::Int32: comp = C::INT; break;
    case VoxelType::Float32: comp = C::FLOAT; break;
  }
  io->SetComponentType(comp);
  io->SetNumberOfComponents(1);
  io->SetUseCompression(true);
  io->SetFileName(path.string());
  itk::ImageIORegion region(3);
  for (unsigned i = 0; i < 3; ++i) {
    region.SetIndex(i, 0);
    region.SetSize(i, itk::SizeValueType(v.dims()[int(i)]));
  }
  io->SetIORegion(region);
  try {
    io->WriteImageInformation();
    io->Write(v.data());
  } catch (const itk::ExceptionObject& e) {
    throw Error(ErrorKind::Io, path.string() + ": ITK could not write it: " + oneLine(e.GetDescription()));
  }
}

}  // namespace ll::io::detail
