// CT slice stacks read one slice at a time, so the profile path's working set is one slice whatever
// the stack's size. Sources:
// - a folder of slices (TIFF, PNG, BMP, JPEG; 8 or 16 bit), names in natural order ("img2" before
//   "img10"), optionally filtered by a glob on the file name ("*.tif") and a slice range;
// - one multi-page TIFF (its pages are read once, at open: the working set is then the stack);
// - a MetaImage (.mhd header with a raw file, or .mha) or a raw file with given dimensions, read
//   slice by slice from the file;
// - a DICOM series (a folder of .dcm or DICOM-marked files, or one multi-frame file): ordered by
//   position, voxel size and the rescale to HU from the headers (dicom_series.h).
// Voxel size comes from the metadata (MetaImage ElementSpacing) or from the caller; none is invented.
// Every problem (missing or unreadable slice, mixed sizes or bit depths, an empty stack, non-image
// files, a short raw file) is an InputError that names the file and the fix.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pavetwin::imaging {

// One greyscale slice, row-major, values as read (8-bit data keeps 0-255).
struct Slice {
  int width = 0, height = 0;
  std::vector<std::uint16_t> pixels;
  std::uint16_t at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

// Stored grey -> physical value (CT numbers in HU for DICOM): value = slope * grey + intercept.
struct Rescale {
  double slope = 1.0, intercept = 0.0;
  std::string unit;
};

struct DicomSeries;

struct StackOptions {
  std::string glob;                 // e.g. "*.tif"; empty: every image file in the folder
  int first = 0, last = -1;         // slice range (inclusive, after sorting); last -1: to the end
  // Raw files: dimensions and element type, required for .raw (MetaImage headers give them).
  int raw_width = 0, raw_height = 0, raw_depth = 0;
  int raw_bits = 16;
  bool raw_big_endian = false;
  std::size_t raw_header_bytes = 0;
  std::optional<double> voxel_m;    // overrides the metadata
};

class SliceStack {
 public:
  // Opens a folder, a multi-page TIFF, a .mhd/.mha or a .raw; throws InputError with the reason.
  static SliceStack open(const std::filesystem::path& source, const StackOptions& options = {});

  int width() const { return width_; }
  int height() const { return height_; }
  int depth() const { return static_cast<int>(count_); }
  int bits() const { return bits_; }           // 8 or 16
  std::optional<double> voxel_m() const { return voxel_m_; }
  std::optional<Rescale> rescale() const { return rescale_; }
  std::string name() const { return source_.string(); }
  std::string slice_name(int k) const;
  // Reads slice k (0 = first of the range); throws InputError naming the file on failure.
  Slice read(int k) const;
  // The same into `out` (width x height values), without a slice of its own.
  void read_into(int k, std::uint16_t* out) const;
  // The voxel size, or an error naming what needs it and how to give it.
  double require_voxel_m(const std::string& what) const;

 private:
  enum class Kind { files, pages, raw, dicom };
  Kind kind_ = Kind::files;
  std::filesystem::path source_;
  std::vector<std::filesystem::path> files_;
  std::shared_ptr<std::vector<Slice>> pages_;
  std::filesystem::path raw_file_;
  std::size_t raw_offset_ = 0;
  bool raw_big_endian_ = false;
  int first_ = 0;
  std::size_t count_ = 0;
  int width_ = 0, height_ = 0, bits_ = 8;
  std::optional<double> voxel_m_;
  std::optional<Rescale> rescale_;
  std::shared_ptr<const DicomSeries> dicom_;
};

}  // namespace pavetwin::imaging
