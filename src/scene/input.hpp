#pragma once
// One input resolver for every command and the viewer: what a path names, the volume it holds,
// and the transfer function and view it is shown with when the user names none.
//
//   PATH                         reads
//   a volume file                the file (NIfTI, NRRD, MetaImage, RAW, .inv3; io::readVolume)
//   a DICOM folder               the series (io::readVolume; --dicom-series picks one)
//   a `layerlens mri` folder     its layers.nii.gz, with layers.json (band names and ranges, the
//                                TF preset) and its label map (seg.nii.gz)
//   .../layers.nii.gz            the same, when layers.json lies beside it
//
// The default transfer function follows the input (chooseTransferFunction): a layered volume
// gets its bands (layers.json's preset, the band ranges it records), a CT (DICOM / .inv3
// modality CT, or a Hounsfield value range) gets `ct-head`, a T1-weighted MRI (file name or
// series description says T1 / MPRAGE) gets `mri-t1`, anything else the automatic TF from the
// histogram. `why` says which rule chose it, in words (`layerlens info` prints it).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "io/volume_io.hpp"
#include "mri/outputs.hpp"
#include "render/kernel/camera_setup.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::scene {

enum class InputKind { VolumeFile, DicomFolder, LayersFolder, LayersFile };
const char* inputKindName(InputKind k);  // "file", "dicom-folder", "mri-folder", "layers-file"

// What the input is, as far as the default TF is concerned.
enum class Modality { Layered, Ct, MriT1, Mri, Unknown };
const char* modalityName(Modality m);  // "layered", "ct", "mri-t1", "mri", "unknown"

// layers.json, the sidecar `layerlens mri` writes beside layers.nii.gz, is read by
// mri::findLayersJson (mri/outputs.hpp: its format lives in one file).
using mri::LayersInfo;

// True when `dir` is a `layerlens mri` output folder (holds layers.nii.gz or layers.json).
bool isLayersFolder(const std::filesystem::path& dir);

struct InputVolume {
  std::filesystem::path source;      // the path as given
  std::filesystem::path volumePath;  // the file or folder read (layers.nii.gz of an mri folder)
  InputKind kind = InputKind::VolumeFile;
  std::shared_ptr<const Volume> volume;
  std::optional<LayersInfo> layers;  // an mri folder, or layers.nii.gz with layers.json beside it
  std::filesystem::path labelsPath;  // the label map of a layered input (empty: none on disk)
  int frame = 0;                     // the frame read (io::ReadOptions::frame)
  int frames = 1;                    // frames in the file (meta "frames"; 1 for a 3-D file)

  // "PATH holds N frames; showing frame K (--frame)" when frames > 1, else empty.
  std::string frameNote() const;
};

// Reads the volume a path names (no TF work: `convert` uses this). Throws ll::InputError for a
// missing path, an unreadable file, or options.frame past the file's frame count.
InputVolume readInput(const std::filesystem::path& path, const io::ReadOptions& options = {});

// The preset's bands moved onto the band ranges a layered volume records (layers.json): each
// trapezoid named like a band is mapped linearly onto [lo, hi], keeping its shape; bands the
// set does not name are left as they are.
TransferFunction fitTransferFunctionToBands(const TransferFunction& preset, const mri::BandSet& bands);

struct TfChoice {
  TransferFunction tf;  // in data units (resolved against the volume), validated
  std::string origin;   // short: "preset ct-head", "automatic", "file x.json"
  std::string why;      // one sentence: which rule chose it and on what evidence
  Modality modality = Modality::Unknown;
};

// The transfer function for `volume`: tfSpec when not empty ("auto": the automatic TF, else a
// preset name or a TF file), else the default for what the volume is. `layers`: its
// layers.json, when the input is layered. `nameHint`: the input's file or folder name (T1
// evidence). The function `layerlens figures` calls for its --ct / --mri volumes.
TfChoice chooseTransferFunction(const Volume& volume, const std::string& tfSpec, const LayersInfo* layers = nullptr,
                                const std::string& nameHint = {});

// What the volume is, from its meta data, value range and name (the rules above).
Modality detectModality(const Volume& volume, const LayersInfo* layers, const std::string& nameHint,
                        std::string* evidence = nullptr);

// The view every command starts from. One default for `render`, `bench` and the viewer:
// anterior, zoom 1.25 (zoom 1 frames the bounding sphere of the box, whose corners are empty
// for a head; 1.25 fills the image with the head and still shows all of it).
struct DefaultView {
  render::NamedView view = render::NamedView::Anterior;
  double azimuthDeg = 0, elevationDeg = 0;
  double zoom = 1.25;
};
inline constexpr double kDefaultZoom = 1.25;

struct ResolvedInput : InputVolume {
  TransferFunction tf;  // data units
  std::string tfOrigin, why;
  Modality modality = Modality::Unknown;
  std::vector<std::string> bandNames;  // layers.json's bands for a layered input, else the TF's
  bool layered = false;
  bool labelSampling = false;  // label-aware sampling by default (layered input / disjoint TF)
  int initialLayer = 0;        // the band a lens shows when none is named: the innermost
  DefaultView view;
};

// readInput + chooseTransferFunction + the default view. Throws ll::InputError.
ResolvedInput resolveInput(const std::filesystem::path& path, const io::ReadOptions& options = {},
                           const std::string& tfSpec = {});

// The label map of a layered input (seg.nii.gz on the layered volume's grid); null when the
// input has none on disk.
std::shared_ptr<const Volume> readLabels(const InputVolume& input, const io::ReadOptions& options = {});

}  // namespace ll::scene
