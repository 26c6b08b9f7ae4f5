// Writes the seed corpora of the volume and recording fuzz targets into OUT/<target>/, made at
// fuzz time (scripts/fuzz.sh) so that no scan is copied into the repository:
//   - each scan in DATA (LAYERLENS_DATA) that a target reads, downsampled by a stride to at most
//     ~6 voxels an axis (its header, geometry and voxel type kept) and written uncompressed by
//     our own writers (.nii, NIfTI-2 .nii through nifti_clib, .nrrd, .mha);
//   - small phantoms of every voxel type, so seeds exist without the data;
//   - the recordings in DATA/leap cut to their first frames, in their own format and as JSON lines.
// Usage: make_seeds OUT [DATA]
#include <nifti2_io.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "gesture/recording.hpp"
#include "io/volume_io.hpp"
#include "support/downsample.hpp"

namespace fs = std::filesystem;

namespace {

ll::Volume phantom(ll::VoxelType t) {
  ll::Volume v({5, 4, 3}, t, ll::Mat4::scale({0.9, 1.1, 2.5}));
  auto* b = static_cast<unsigned char*>(v.data());
  for (std::size_t n = 0; n < v.byteSize(); ++n) b[n] = (unsigned char)(n * 37 + 11);
  if (t == ll::VoxelType::Float32) std::fill_n(v.dataAs<float>(), v.voxelCount(), 1.5f);
  return v;
}

void writeAll(const ll::Volume& v, const fs::path& out, const std::string& stem) {
  ll::io::writeVolume(v, out / "fuzz_nifti" / (stem + ".nii"));
  ll::io::writeVolume(v, out / "fuzz_nrrd" / (stem + ".nrrd"));
  ll::io::writeVolume(v, out / "fuzz_metaimage" / (stem + ".mha"));
  // NIfTI-2: the NIfTI-1 file converted by nifti_clib itself.
  const fs::path n1 = out / "fuzz_nifti" / (stem + ".nii");
  const fs::path n2 = out / "fuzz_nifti" / (stem + "-n2.nii");
  nifti_image* nim = nifti_image_read(n1.c_str(), 1);
  if (!nim) return;
  nim->nifti_type = NIFTI_FTYPE_NIFTI2_1;
  if (nifti_set_filenames(nim, n2.c_str(), 0, 0) == 0) nifti_image_write(nim);
  nifti_image_free(nim);
}

void cutRecording(const fs::path& in, const fs::path& out) {
  std::ifstream f(in);
  std::stringstream ss;
  ss << f.rdbuf();
  nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, false);
  if (doc.is_discarded() || !doc.contains("frames") || !doc["frames"].is_array()) return;
  auto& fr = doc["frames"];
  // At most 4 frames and 6 kB (below fuzz.sh's -max_len of 8 kB for recordings: a longer seed
  // would be cut, and longer inputs only slow each execution).
  if (fr.size() > 4) fr.erase(fr.begin() + 4, fr.end());
  while (fr.size() > 1 && doc.dump().size() > 6000) fr.erase(fr.end() - 1);
  std::ofstream(out / in.filename()) << doc.dump();
  const auto rec = ll::gesture::parseRecording(doc.dump(), in.string());
  std::ofstream jl(out / (in.stem().string() + ".jsonl"));
  ll::gesture::writeJsonLinesHeader(jl, "ws://127.0.0.1:6437/v6.json");
  for (const auto& frame : rec.frames) ll::gesture::writeJsonLinesFrame(jl, frame);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_seeds OUT [DATA]\n";
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* t : {"fuzz_nifti", "fuzz_nrrd", "fuzz_metaimage", "fuzz_recording"}) fs::create_directories(out / t);
  int n = 0;
  for (auto t : {ll::VoxelType::UInt8, ll::VoxelType::Int16, ll::VoxelType::UInt16, ll::VoxelType::Int32,
                 ll::VoxelType::Float32})
    writeAll(phantom(t), out, "phantom" + std::to_string(n++));
  if (argc < 3) return 0;
  const fs::path data = argv[2];
  for (const char* scan : {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz",
                           "groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz",
                           "mri/stroke_flair_brain_gzip_oblique.nrrd", "mri/HeadMRVolume.mhd",
                           "ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz"}) {
    try {
      const ll::Volume v = ll::io::readVolume(data / scan);
      writeAll(ll::test::downsampleByStride(v, ll::test::strideForAxis(v, 6)), out, fs::path(scan).stem().stem().string());
    } catch (const ll::Error& e) {
      std::cerr << "make_seeds: skipping " << scan << ": " << e.what() << "\n";
    }
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(data / "leap", ec))
    if (e.path().extension() == ".json") cutRecording(e.path(), out / "fuzz_recording");
  return 0;
}
