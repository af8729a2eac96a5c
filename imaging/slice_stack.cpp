// Slice stack readers (OpenCV for image files, a byte reader for raw data).
#include "imaging/slice_stack.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "common/errors.h"
#include "imaging/dicom_series.h"

namespace pavetwin::imaging {
namespace {

bool is_image_extension(std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".tif" || ext == ".tiff" || ext == ".png" || ext == ".bmp" || ext == ".jpg" || ext == ".jpeg" ||
         ext == ".pgm";
}

// "img2" < "img10": digit runs compare by value.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      const std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
      const auto ta = na.find_first_not_of('0'), tb = nb.find_first_not_of('0');
      const std::string va = ta == std::string::npos ? "0" : na.substr(ta), vb = tb == std::string::npos ? "0" : nb.substr(tb);
      if (va.size() != vb.size()) return va.size() < vb.size();
      if (va != vb) return va < vb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// Shell-style glob on a file name: * and ?.
bool glob_match(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

Slice to_slice(const cv::Mat& m, const std::string& name) {
  if (m.empty()) throw InputError(fmt::format("{}: cannot be read as an image (corrupt or not an image); replace or remove it", name));
  if (m.channels() != 1) throw InputError(fmt::format("{}: has {} channels; CT slices must be greyscale", name, m.channels()));
  Slice s;
  s.width = m.cols;
  s.height = m.rows;
  s.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  if (m.depth() == CV_8U) {
    for (int y = 0; y < m.rows; ++y) {
      const auto* row = m.ptr<std::uint8_t>(y);
      std::copy(row, row + m.cols, s.pixels.begin() + static_cast<long>(y) * m.cols);
    }
  } else if (m.depth() == CV_16U) {
    for (int y = 0; y < m.rows; ++y) {
      const auto* row = m.ptr<std::uint16_t>(y);
      std::copy(row, row + m.cols, s.pixels.begin() + static_cast<long>(y) * m.cols);
    }
  } else {
    throw InputError(fmt::format("{}: pixel type is neither 8- nor 16-bit unsigned; convert the stack", name));
  }
  return s;
}

int bits_of(const cv::Mat& m) { return m.depth() == CV_16U ? 16 : 8; }

// MetaImage header: "Key = value" lines up to ElementDataFile.
std::map<std::string, std::string> read_metaimage_header(const std::filesystem::path& file, std::size_t& header_bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot be opened", file.string()));
  std::map<std::string, std::string> keys;
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t\r"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    keys[key] = value;
    if (key == "ElementDataFile") break;
  }
  header_bytes = static_cast<std::size_t>(in.tellg());
  return keys;
}

}  // namespace

SliceStack SliceStack::open(const std::filesystem::path& source, const StackOptions& o) {
  SliceStack s;
  s.source_ = source;
  s.voxel_m_ = o.voxel_m;
  if (!std::filesystem::exists(source)) throw InputError(fmt::format("{}: no such file or folder", source.string()));
  std::string ext = source.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  std::size_t total = 0;
  auto open_dicom = [&](const std::vector<std::filesystem::path>& files) {
    s.kind_ = Kind::dicom;
    auto series = std::make_shared<DicomSeries>(open_dicom_series(source, files));
    s.width_ = series->width;
    s.height_ = series->height;
    s.bits_ = 16;
    total = series->frames > 1 ? static_cast<std::size_t>(series->frames) : series->files.size();
    if (!o.voxel_m) s.voxel_m_ = series->voxel_m;
    s.rescale_ = series->rescale;
    s.dicom_ = std::move(series);
  };
  std::vector<std::filesystem::path> dicom_files;
  if (std::filesystem::is_directory(source)) {
    for (const auto& e : std::filesystem::directory_iterator(source)) {
      if (!e.is_regular_file() || (!o.glob.empty() && !glob_match(o.glob, e.path().filename().string()))) continue;
      std::string x = e.path().extension().string();
      std::transform(x.begin(), x.end(), x.begin(), [](unsigned char c) { return std::tolower(c); });
      if (x == ".dcm" || (!is_image_extension(x) && is_dicom_file(e.path()))) dicom_files.push_back(e.path());
    }
  }
  if (!dicom_files.empty()) {
    open_dicom(dicom_files);
  } else if (std::filesystem::is_directory(source)) {
    s.kind_ = Kind::files;
    std::vector<std::string> names;
    std::vector<std::string> skipped;
    for (const auto& e : std::filesystem::directory_iterator(source)) {
      if (!e.is_regular_file()) continue;
      const std::string name = e.path().filename().string();
      if (!o.glob.empty() && !glob_match(o.glob, name)) continue;
      if (is_image_extension(e.path().extension().string())) {
        names.push_back(name);
      } else if (!o.glob.empty()) {
        throw InputError(fmt::format("{}: matches '{}' but is not an image file (TIFF, PNG, BMP, JPEG)", e.path().string(), o.glob));
      } else {
        skipped.push_back(name);
      }
    }
    if (names.empty()) {
      throw InputError(fmt::format("{}: no slice images in the folder{}; give a folder of TIFF/PNG/BMP/JPEG slices",
                                   source.string(), o.glob.empty() ? "" : fmt::format(" matching '{}'", o.glob)));
    }
    std::sort(names.begin(), names.end(), natural_less);
    for (const auto& n : names) s.files_.push_back(source / n);
    total = s.files_.size();
    const cv::Mat first = cv::imread(s.files_.front().string(), cv::IMREAD_UNCHANGED);
    const Slice f = to_slice(first, s.files_.front().string());
    s.width_ = f.width;
    s.height_ = f.height;
    s.bits_ = bits_of(first);
  } else if (ext == ".dcm" || is_dicom_file(source)) {
    open_dicom({source});
  } else if (ext == ".mhd" || ext == ".mha" || ext == ".raw") {
    s.kind_ = Kind::raw;
    int bits = o.raw_bits;
    if (ext == ".raw") {
      if (o.raw_width <= 0 || o.raw_height <= 0 || o.raw_depth <= 0) {
        throw InputError(fmt::format("{}: a raw file needs its dimensions: give --raw-size WIDTH HEIGHT DEPTH (and --raw-bits)",
                                     source.string()));
      }
      s.width_ = o.raw_width;
      s.height_ = o.raw_height;
      total = static_cast<std::size_t>(o.raw_depth);
      s.raw_file_ = source;
      s.raw_offset_ = o.raw_header_bytes;
      s.raw_big_endian_ = o.raw_big_endian;
    } else {
      std::size_t header = 0;
      auto keys = read_metaimage_header(source, header);
      auto need = [&](const char* key) -> std::string {
        if (!keys.count(key)) throw InputError(fmt::format("{}: MetaImage header lacks '{}'", source.string(), key));
        return keys[key];
      };
      std::istringstream dims(need("DimSize"));
      int d = 1;
      dims >> s.width_ >> s.height_ >> d;
      if (s.width_ <= 0 || s.height_ <= 0 || d <= 0) throw InputError(fmt::format("{}: DimSize must give 3 positive sizes", source.string()));
      total = static_cast<std::size_t>(d);
      const std::string type = need("ElementType");
      if (type == "MET_UCHAR") {
        bits = 8;
      } else if (type == "MET_USHORT") {
        bits = 16;
      } else {
        throw InputError(fmt::format("{}: ElementType {} is not supported; use MET_UCHAR or MET_USHORT", source.string(), type));
      }
      if (keys.count("ElementSpacing") && !o.voxel_m) {
        std::istringstream sp(keys["ElementSpacing"]);
        double sx = 0, sy = 0, sz = 0;
        sp >> sx >> sy >> sz;
        if (sx > 0 && (sx != sy || (sz > 0 && sz != sx))) {
          throw InputError(fmt::format("{}: ElementSpacing {} is not isotropic; resample the stack to cubic voxels", source.string(),
                                       keys["ElementSpacing"]));
        }
        // MetaImage spacing is in the scanner's unit, millimetres by convention.
        if (sx > 0) s.voxel_m_ = sx * 1e-3;
      }
      s.raw_big_endian_ = keys.count("BinaryDataByteOrderMSB") && keys["BinaryDataByteOrderMSB"] == "True";
      const std::string data = need("ElementDataFile");
      if (data == "LOCAL") {
        s.raw_file_ = source;
        s.raw_offset_ = header;
      } else {
        s.raw_file_ = source.parent_path() / data;
        s.raw_offset_ = 0;
      }
    }
    s.bits_ = bits;
    const std::size_t need_bytes = s.raw_offset_ + total * static_cast<std::size_t>(s.width_) * s.height_ * (bits / 8);
    if (!std::filesystem::exists(s.raw_file_)) throw InputError(fmt::format("{}: data file {} is missing", source.string(), s.raw_file_.string()));
    if (std::filesystem::file_size(s.raw_file_) < need_bytes) {
      throw InputError(fmt::format("{}: is {} bytes, the dimensions need {}; check the size and bit depth",
                                   s.raw_file_.string(), std::filesystem::file_size(s.raw_file_), need_bytes));
    }
  } else if (ext == ".tif" || ext == ".tiff") {
    s.kind_ = Kind::pages;
    std::vector<cv::Mat> pages;
    if (!cv::imreadmulti(source.string(), pages, cv::IMREAD_UNCHANGED) || pages.empty()) {
      throw InputError(fmt::format("{}: cannot be read as a (multi-page) TIFF", source.string()));
    }
    s.pages_ = std::make_shared<std::vector<Slice>>();
    for (std::size_t k = 0; k < pages.size(); ++k) s.pages_->push_back(to_slice(pages[k], fmt::format("{} page {}", source.string(), k)));
    s.width_ = s.pages_->front().width;
    s.height_ = s.pages_->front().height;
    s.bits_ = bits_of(pages.front());
    for (std::size_t k = 0; k < s.pages_->size(); ++k) {
      if ((*s.pages_)[k].width != s.width_ || (*s.pages_)[k].height != s.height_) {
        throw InputError(fmt::format("{}: page {} is {}x{}, page 0 is {}x{}; a stack needs one size", source.string(), k,
                                     (*s.pages_)[k].width, (*s.pages_)[k].height, s.width_, s.height_));
      }
    }
    total = s.pages_->size();
  } else {
    throw InputError(fmt::format("{}: not a folder of slices, a multi-page TIFF, a DICOM series, a .mhd/.mha or a .raw", source.string()));
  }
  const int last = o.last < 0 ? static_cast<int>(total) - 1 : o.last;
  if (o.first < 0 || o.first > last || last >= static_cast<int>(total)) {
    throw InputError(fmt::format("{}: slice range {}..{} is outside the stack's 0..{}", source.string(), o.first, last, total - 1));
  }
  s.first_ = o.first;
  s.count_ = static_cast<std::size_t>(last - o.first + 1);
  if (s.voxel_m_ && !(*s.voxel_m_ > 0.0)) throw InputError(fmt::format("{}: the voxel size must be positive", source.string()));
  return s;
}

std::string SliceStack::slice_name(int k) const {
  if (kind_ == Kind::files) return files_[static_cast<std::size_t>(first_ + k)].string();
  if (kind_ == Kind::dicom && dicom_->frames == 1) return dicom_->files[static_cast<std::size_t>(first_ + k)].string();
  return fmt::format("{} slice {}", source_.string(), first_ + k);
}

Slice SliceStack::read(int k) const {
  Slice s;
  s.width = width_;
  s.height = height_;
  s.pixels.resize(static_cast<std::size_t>(width_) * height_);
  read_into(k, s.pixels.data());
  return s;
}

void SliceStack::read_into(int k, std::uint16_t* out) const {
  if (k < 0 || k >= depth()) throw InputError(fmt::format("{}: slice {} is outside 0..{}", name(), k, depth() - 1));
  const std::size_t idx = static_cast<std::size_t>(first_ + k), n = static_cast<std::size_t>(width_) * height_;
  auto copy = [&](const Slice& s) { std::copy(s.pixels.begin(), s.pixels.end(), out); };
  if (kind_ == Kind::pages) return copy((*pages_)[idx]);
  if (kind_ == Kind::dicom) return copy(read_dicom_slice(*dicom_, static_cast<int>(idx)));
  if (kind_ == Kind::files) {
    const auto& f = files_[idx];
    if (!std::filesystem::exists(f)) throw InputError(fmt::format("{}: slice is missing (deleted after the stack was opened)", f.string()));
    const cv::Mat m = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
    if (m.empty() || m.channels() != 1 || (m.depth() != CV_8U && m.depth() != CV_16U)) to_slice(m, f.string());  // throws the reason
    if (m.cols != width_ || m.rows != height_) {
      throw InputError(fmt::format("{}: is {}x{}, the stack's first slice is {}x{}; a stack needs one size (crop or remove it)",
                                   f.string(), m.cols, m.rows, width_, height_));
    }
    if (bits_of(m) != bits_) {
      throw InputError(fmt::format("{}: is {}-bit, the first slice is {}-bit; convert the stack to one bit depth", f.string(),
                                   bits_of(m), bits_));
    }
    for (int y = 0; y < m.rows; ++y) {
      std::uint16_t* row = out + static_cast<std::size_t>(y) * width_;
      if (m.depth() == CV_8U) {
        std::copy_n(m.ptr<std::uint8_t>(y), width_, row);
      } else {
        std::copy_n(m.ptr<std::uint16_t>(y), width_, row);
      }
    }
    return;
  }
  std::ifstream in(raw_file_, std::ios::binary);
  const std::size_t bytes = n * (bits_ / 8);
  in.seekg(static_cast<std::streamoff>(raw_offset_ + idx * bytes));
  std::vector<unsigned char> buf(bytes);
  if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(bytes))) {
    throw InputError(fmt::format("{}: cannot read slice {} (file too short?)", raw_file_.string(), idx));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (bits_ == 8) {
      out[i] = buf[i];
    } else {
      const unsigned a = buf[2 * i], b = buf[2 * i + 1];
      out[i] = static_cast<std::uint16_t>(raw_big_endian_ ? (a << 8) | b : (b << 8) | a);
    }
  }
}

double SliceStack::require_voxel_m(const std::string& what) const {
  if (voxel_m_) return *voxel_m_;
  throw InputError(fmt::format("{}: {} needs the voxel size, which the stack does not state; give it with --voxel (e.g. --voxel \"0.1 mm\")",
                               name(), what));
}

}  // namespace pavetwin::imaging
