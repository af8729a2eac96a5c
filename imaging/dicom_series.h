// DICOM series (GDCM from Debian): a folder of single-frame slices, or one multi-frame file. The
// slices are ordered by their position along the slice normal (ImagePositionPatient against
// ImageOrientationPatient), not by file name; the voxel size comes from PixelSpacing and the
// spacing of those positions (SliceThickness where there is one slice), and must be cubic within
// 1 % (resample otherwise); Rescale Slope and Intercept map stored values to HU. Pixels are kept as
// 16-bit unsigned values: signed data is offset by 32768 (the rescale is adjusted so HU are exact).
// Every slice must share the first one's size, pixel format, orientation and rescale.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "imaging/slice_stack.h"

namespace pavetwin::imaging {

struct DicomSeries {
  std::vector<std::filesystem::path> files;  // in the order of position along the normal
  int width = 0, height = 0, frames = 1;     // frames > 1: one multi-frame file
  double voxel_m = 0.0;
  Rescale rescale;                           // stored uint16 -> HU
  bool is_signed = false;
  int bits_stored = 16;
};

// Whether `path` is a DICOM file (the "DICM" mark after the 128-byte preamble).
bool is_dicom_file(const std::filesystem::path& path);

// Reads every header of the series in a folder (or one file) and checks it; throws InputError.
DicomSeries open_dicom_series(const std::filesystem::path& source, const std::vector<std::filesystem::path>& files);

// Slice k (in position order) as stored uint16.
Slice read_dicom_slice(const DicomSeries& series, int k);

// Writes a series (for tests and tools): one CT slice a file, signed 16-bit, HU = stored * slope + intercept.
void write_dicom_series(const std::filesystem::path& folder, const std::vector<std::vector<std::int16_t>>& slices, int width, int height,
                        double voxel_mm, double slope, double intercept, bool reverse_names = false);

}  // namespace pavetwin::imaging
