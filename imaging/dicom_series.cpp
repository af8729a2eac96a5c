// DICOM series through GDCM: headers (up to the pixel data) at open, pixels per slice on demand.
#include "imaging/dicom_series.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <gdcmAttribute.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmMediaStorage.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <gdcmUIDGenerator.h>

#include "common/errors.h"

namespace pavetwin::imaging {
namespace {

struct Header {
  std::filesystem::path file;
  std::vector<unsigned int> dims;
  std::vector<double> spacing, origin, cosines, rescale;  // rescale: intercept, slope
  gdcm::PixelFormat format;
  std::string series_uid;
  double position = 0.0;  // along the slice normal [mm]
};

Header read_header(const std::filesystem::path& file) {
  gdcm::Trace::WarningOff();  // GDCM's own notes go to stderr; what matters is checked and said here
  gdcm::Reader r;
  r.SetFileName(file.string().c_str());
  if (!r.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010))) {
    throw InputError(fmt::format("{}: cannot be read as DICOM (corrupt or not DICOM); replace or remove it", file.string()));
  }
  const gdcm::File& f = r.GetFile();
  Header h;
  h.file = file;
  h.dims = gdcm::ImageHelper::GetDimensionsValue(f);
  h.spacing = gdcm::ImageHelper::GetSpacingValue(f);
  h.origin = gdcm::ImageHelper::GetOriginValue(f);
  h.cosines = gdcm::ImageHelper::GetDirectionCosinesValue(f);
  h.rescale = gdcm::ImageHelper::GetRescaleInterceptSlopeValue(f);
  h.format = gdcm::ImageHelper::GetPixelFormatValue(f);
  gdcm::Attribute<0x0020, 0x000e> uid;
  if (f.GetDataSet().FindDataElement(uid.GetTag())) {
    uid.SetFromDataSet(f.GetDataSet());
    h.series_uid = uid.GetValue();
  }
  if (h.dims.size() < 2 || h.dims[0] == 0 || h.dims[1] == 0) throw InputError(fmt::format("{}: a DICOM file without an image", file.string()));
  if (h.format.GetSamplesPerPixel() != 1) {
    throw InputError(fmt::format("{}: {} samples per pixel; CT slices must be greyscale", file.string(), h.format.GetSamplesPerPixel()));
  }
  if (h.format.GetBitsAllocated() != 8 && h.format.GetBitsAllocated() != 16) {
    throw InputError(fmt::format("{}: {} bits allocated per pixel; 8 or 16 are read", file.string(), h.format.GetBitsAllocated()));
  }
  const std::array<double, 3> row{h.cosines[0], h.cosines[1], h.cosines[2]}, col{h.cosines[3], h.cosines[4], h.cosines[5]};
  const std::array<double, 3> n{row[1] * col[2] - row[2] * col[1], row[2] * col[0] - row[0] * col[2], row[0] * col[1] - row[1] * col[0]};
  h.position = h.origin[0] * n[0] + h.origin[1] * n[1] + h.origin[2] * n[2];
  return h;
}

}  // namespace

bool is_dicom_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char mark[4] = {0, 0, 0, 0};
  in.seekg(128);
  return in.read(mark, 4) && std::string(mark, 4) == "DICM";
}

DicomSeries open_dicom_series(const std::filesystem::path& source, const std::vector<std::filesystem::path>& files) {
  if (files.empty()) throw InputError(fmt::format("{}: no DICOM files", source.string()));
  std::vector<Header> hs;
  for (const auto& f : files) hs.push_back(read_header(f));
  const Header& h0 = hs.front();
  for (const auto& h : hs) {
    auto differs = [&](const char* what, const std::string& fix) {
      throw InputError(fmt::format("{}: its {} differs from {}'s; a stack is one series ({})", h.file.string(), what, h0.file.string(), fix));
    };
    if (h.series_uid != h0.series_uid) differs("series (SeriesInstanceUID)", "put each series in a folder of its own");
    if (h.dims[0] != h0.dims[0] || h.dims[1] != h0.dims[1]) differs("size", "crop or remove it");
    if (!(h.format == h0.format)) differs("pixel format", "convert the series to one format");
    for (int i = 0; i < 6; ++i) {
      if (std::abs(h.cosines[i] - h0.cosines[i]) > 1e-4) differs("orientation (ImageOrientationPatient)", "reslice the series");
    }
    if (std::abs(h.rescale[0] - h0.rescale[0]) > 1e-9 || std::abs(h.rescale[1] - h0.rescale[1]) > 1e-12) {
      differs("Rescale Slope or Intercept", "rescale the series to one slope and intercept");
    }
  }
  std::sort(hs.begin(), hs.end(), [](const Header& a, const Header& b) { return a.position < b.position; });
  DicomSeries s;
  s.width = static_cast<int>(h0.dims[0]);
  s.height = static_cast<int>(h0.dims[1]);
  s.frames = h0.dims.size() > 2 ? static_cast<int>(h0.dims[2]) : 1;
  if (hs.size() > 1 && s.frames > 1) throw InputError(fmt::format("{}: a folder of multi-frame files; give one file at a time", source.string()));
  s.is_signed = h0.format.GetPixelRepresentation() == 1;
  s.bits_stored = h0.format.GetBitsAllocated();
  for (const auto& h : hs) s.files.push_back(h.file);
  const double pixel_mm = h0.spacing[0];
  if (std::abs(h0.spacing[1] - pixel_mm) > 0.01 * pixel_mm) {
    throw InputError(fmt::format("{}: PixelSpacing {} x {} mm is not square; resample the series to cubic voxels", h0.file.string(), h0.spacing[0],
                                 h0.spacing[1]));
  }
  double slice_mm = h0.spacing.size() > 2 ? h0.spacing[2] : pixel_mm;
  if (hs.size() > 1) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < hs.size(); ++i) gaps.push_back(hs[i].position - hs[i - 1].position);
    for (std::size_t i = 0; i < gaps.size(); ++i) {
      if (gaps[i] < 1e-6) {
        throw InputError(fmt::format("{} and {}: two slices at one position ({} mm); remove the duplicate", hs[i].file.string(),
                                     hs[i + 1].file.string(), hs[i].position));
      }
    }
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    slice_mm = gaps[gaps.size() / 2];
  }
  if (std::abs(slice_mm - pixel_mm) > 0.01 * pixel_mm) {
    throw InputError(fmt::format("{}: the slices are {:.4g} mm apart and the pixels {:.4g} mm wide; resample the series to cubic voxels",
                                 source.string(), slice_mm, pixel_mm));
  }
  s.voxel_m = pixel_mm * 1e-3;
  // Stored value u (uint16) = raw + offset; HU = slope * raw + intercept = slope * u + (intercept - slope * offset).
  const double offset = s.is_signed ? 32768.0 : 0.0;
  s.rescale.slope = h0.rescale[1];
  s.rescale.intercept = h0.rescale[0] - h0.rescale[1] * offset;
  s.rescale.unit = "HU";
  return s;
}

Slice read_dicom_slice(const DicomSeries& s, int k) {
  const auto& file = s.files[s.frames > 1 ? 0 : static_cast<std::size_t>(k)];
  gdcm::ImageReader r;
  r.SetFileName(file.string().c_str());
  if (!r.Read()) throw InputError(fmt::format("{}: the pixel data cannot be read (corrupt, or a compression GDCM lacks)", file.string()));
  const gdcm::Image& im = r.GetImage();
  std::vector<char> buf(im.GetBufferLength());
  if (!im.GetBuffer(buf.data())) throw InputError(fmt::format("{}: the pixel data cannot be decoded", file.string()));
  Slice out;
  out.width = s.width;
  out.height = s.height;
  const std::size_t n = static_cast<std::size_t>(s.width) * s.height;
  const std::size_t frame = s.frames > 1 ? static_cast<std::size_t>(k) : 0;
  const std::size_t bytes = s.bits_stored / 8;
  if (buf.size() < (frame + 1) * n * bytes) throw InputError(fmt::format("{}: the pixel data is shorter than its size", file.string()));
  out.pixels.resize(n);
  const char* p = buf.data() + frame * n * bytes;
  for (std::size_t i = 0; i < n; ++i) {
    if (bytes == 1) {
      out.pixels[i] = s.is_signed ? static_cast<std::uint16_t>(static_cast<int>(static_cast<std::int8_t>(p[i])) + 32768)
                                  : static_cast<std::uint8_t>(p[i]);
    } else {
      std::uint16_t v;
      std::memcpy(&v, p + 2 * i, 2);
      out.pixels[i] = s.is_signed ? static_cast<std::uint16_t>(static_cast<int>(static_cast<std::int16_t>(v)) + 32768) : v;
    }
  }
  return out;
}

void write_dicom_series(const std::filesystem::path& folder, const std::vector<std::vector<std::int16_t>>& slices, int width, int height,
                        double voxel_mm, double slope, double intercept, bool reverse_names) {
  std::filesystem::create_directories(folder);
  gdcm::Trace::WarningOff();
  gdcm::UIDGenerator uid;
  const std::string study = uid.Generate(), series = uid.Generate();
  for (std::size_t k = 0; k < slices.size(); ++k) {
    gdcm::ImageWriter w;
    gdcm::Image& im = w.GetImage();
    im.SetNumberOfDimensions(2);
    im.SetDimension(0, static_cast<unsigned int>(width));
    im.SetDimension(1, static_cast<unsigned int>(height));
    im.SetSpacing(0, voxel_mm);
    im.SetSpacing(1, voxel_mm);
    im.SetOrigin(0, 0.0);
    im.SetOrigin(1, 0.0);
    im.SetOrigin(2, static_cast<double>(k) * voxel_mm);
    const double cosines[6] = {1, 0, 0, 0, 1, 0};
    im.SetDirectionCosines(cosines);
    im.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    im.SetPixelFormat(gdcm::PixelFormat(gdcm::PixelFormat::INT16));
    im.SetSlope(slope);
    im.SetIntercept(intercept);
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetByteValue(reinterpret_cast<const char*>(slices[k].data()), static_cast<std::uint32_t>(slices[k].size() * 2));
    im.SetDataElement(pixels);
    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    gdcm::Attribute<0x0008, 0x0016> sop_class;
    sop_class.SetValue(gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage));
    ds.Replace(sop_class.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0018> sop;
    sop.SetValue(uid.Generate());
    ds.Replace(sop.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0060> modality;
    modality.SetValue("CT");
    ds.Replace(modality.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x000d> st;
    st.SetValue(study);
    ds.Replace(st.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x000e> se;
    se.SetValue(series);
    ds.Replace(se.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x0013> number;
    number.SetValue(static_cast<int>(k + 1));
    ds.Replace(number.GetAsDataElement());
    const std::size_t name = reverse_names ? slices.size() - 1 - k : k;
    const auto file = folder / fmt::format("IM{:04}.dcm", name);
    w.SetFileName(file.string().c_str());
    if (!w.Write()) throw InputError(fmt::format("{}: cannot be written", file.string()));
  }
}

}  // namespace pavetwin::imaging
