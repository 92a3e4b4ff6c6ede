#include "common/image/image_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <atomic>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <tinyexr.h>

// stb_image_write, compiled here with internal linkage so no other translation unit can clash.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace ris {

namespace {

void check_writable(const std::string& path, const Image& image) {
  if (image.empty()) throw ImageIoError(path + ": cannot write an empty image");
}

// stb's callback interface: append the encoded bytes to a string.
void append_to_string(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageIoError(path + ": cannot open for reading");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

// The writer of an image file by extension: a function of the path to write to.
using FileWriter = std::function<bool(const std::string&)>;

FileWriter bytes_writer(const std::string& path, std::string bytes) {
  return [path, bytes = std::move(bytes)](const std::string& target) {
    errno = 0;
    std::ofstream out(target, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (out) return true;
    // errno is what the failing open, write or close left (ENOSPC on a full disk, EFBIG, EACCES).
    const int why = errno;
    throw ImageIoError(path + ": cannot write" + (why != 0 ? std::string(": ") + std::strerror(why) : ""));
  };
}

FileWriter png_writer(const std::string& path, const Image& image) {
  check_writable(path, image);
  std::vector<unsigned char> bytes(image.pixel_count() * 3);
  for (size_t i = 0; i < image.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) bytes[3 * i + c] = srgb_byte(image.pixels()[i][c]);
  std::string encoded;
  if (!stbi_write_png_to_func(append_to_string, &encoded, image.width(), image.height(), 3, bytes.data(),
                              image.width() * 3))
    throw ImageIoError(path + ": PNG encoding failed");
  return bytes_writer(path, std::move(encoded));
}

FileWriter hdr_writer(const std::string& path, const Image& image) {
  check_writable(path, image);
  std::string encoded;
  const float* data = &image.pixels()[0].r;
  if (!stbi_write_hdr_to_func(append_to_string, &encoded, image.width(), image.height(), 3, data))
    throw ImageIoError(path + ": HDR encoding failed");
  return bytes_writer(path, std::move(encoded));
}

// PFM (Portable Float Map): "PF\n<w> <h>\n<scale>\n", negative scale = little-endian, then float RGB
// rows from the bottom of the image to the top.
FileWriter pfm_writer(const std::string& path, const Image& image) {
  check_writable(path, image);
  std::string bytes = "PF\n" + std::to_string(image.width()) + " " + std::to_string(image.height()) + "\n";
  bytes += std::endian::native == std::endian::little ? "-1.0\n" : "1.0\n";
  size_t header = bytes.size(), row = static_cast<size_t>(image.width()) * sizeof(Rgb);
  bytes.resize(header + row * image.height());
  for (int y = 0; y < image.height(); ++y)
    std::memcpy(&bytes[header + row * (image.height() - 1 - y)], &image.at(0, y), row);
  return bytes_writer(path, std::move(bytes));
}

// The image is referenced, not copied: the writer runs before add_image returns.
FileWriter exr_writer(const std::string& path, const Image& image) {
  check_writable(path, image);
  return [path, &image](const std::string& target) {
    // tinyexr's SaveEXR leaks its header when it cannot open the file: make sure it can.
    if (!std::ofstream(target, std::ios::binary)) return false;
    const char* err = nullptr;
    int rc = SaveEXR(&image.pixels()[0].r, image.width(), image.height(), 3, 0, target.c_str(), &err);
    if (rc != TINYEXR_SUCCESS) {
      std::string why = path + ": EXR: " + (err ? err : "write failed");
      if (err) FreeEXRErrorMessage(err);
      throw ImageIoError(why);
    }
    return true;
  };
}

FileWriter image_writer(const std::string& path, const Image& image) {
  std::string ext = lower_extension(path);
  if (ext == ".png") return png_writer(path, image);
  if (ext == ".hdr") return hdr_writer(path, image);
  if (ext == ".pfm") return pfm_writer(path, image);
  if (ext == ".exr") return exr_writer(path, image);
  throw ImageIoError(path + ": unknown image extension '" + ext + "' (use .png .hdr .pfm .exr)");
}

}  // namespace

OutputFiles::~OutputFiles() { discard(); }

void OutputFiles::discard() {
  std::error_code ec;
  for (const Staged& s : staged_) std::filesystem::remove(s.tmp, ec);
  staged_.clear();
}

void OutputFiles::add(const std::string& path, const std::function<bool(const std::string&)>& write) {
  auto failure = [&](const std::string& why) {
    discard();
    return ImageIoError(why.empty() ? path + ": cannot write" : why);
  };
  std::error_code ec;
  // A path that exists and is neither a regular file nor a directory (/dev/null, /dev/full, a FIFO)
  // is written in place: renaming a temporary over it would replace the device node itself.
  const std::filesystem::file_status existing = std::filesystem::status(path, ec);
  const bool in_place = !ec && std::filesystem::exists(existing) && !std::filesystem::is_regular_file(existing) &&
                        !std::filesystem::is_directory(existing);
  static std::atomic<unsigned> counter{0};
  const std::string target =
      in_place ? path : path + ".tmp" + std::to_string(getpid()) + "." + std::to_string(counter++);
  if (!in_place) staged_.push_back({path, target});
  bool ok = false;
  std::string why;
  try {
    ok = write(target);
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (!ok) throw failure(why);
}

void OutputFiles::add_bytes(const std::string& path, const std::string& bytes) { add(path, bytes_writer(path, bytes)); }

void OutputFiles::add_image(const std::string& path, const Image& image) {
  FileWriter write;
  try {
    write = image_writer(path, image);
  } catch (const ImageIoError&) {
    discard();
    throw;
  }
  add(path, write);
}

void OutputFiles::commit() {
  std::error_code ec;
  for (size_t i = 0; i < staged_.size(); ++i) {
    std::filesystem::rename(staged_[i].tmp, staged_[i].path, ec);
    if (!ec) continue;
    const std::string why = "cannot rename " + staged_[i].tmp + " to " + staged_[i].path + ": " + ec.message();
    for (size_t j = 0; j < i; ++j) std::filesystem::remove(staged_[j].path, ec);
    staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
    discard();
    throw ImageIoError(why);
  }
  staged_.clear();
}

void write_file_atomically(const std::string& path, const std::function<bool(const std::string&)>& write) {
  OutputFiles files;
  files.add(path, write);
  files.commit();
}

void write_bytes_atomically(const std::string& path, const std::string& bytes) {
  write_file_atomically(path, bytes_writer(path, bytes));
}

void write_png(const std::string& path, const Image& image) { write_file_atomically(path, png_writer(path, image)); }
void write_hdr(const std::string& path, const Image& image) { write_file_atomically(path, hdr_writer(path, image)); }
void write_pfm(const std::string& path, const Image& image) { write_file_atomically(path, pfm_writer(path, image)); }
void write_exr(const std::string& path, const Image& image) { write_file_atomically(path, exr_writer(path, image)); }
void write_image(const std::string& path, const Image& image) {
  write_file_atomically(path, image_writer(path, image));
}

Image read_pfm(const std::string& path) {
  std::string bytes = read_whole_file(path);
  std::istringstream header(bytes);
  std::string magic;
  long long width = 0, height = 0;
  double scale = 0;
  header >> magic >> width >> height >> scale;
  if (!header || (magic != "PF" && magic != "Pf") || scale == 0 || !std::isfinite(scale))
    throw ImageIoError(path + ": not a PFM file (bad header)");
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    throw ImageIoError(path + ": PFM size " + std::to_string(width) + "x" + std::to_string(height) +
                       " out of range");
  // Exactly one whitespace character separates the scale from the raster.
  size_t offset = static_cast<size_t>(header.tellg()) + 1;
  int channels = magic == "PF" ? 3 : 1;
  size_t count = static_cast<size_t>(width) * height * channels;
  if (bytes.size() < offset + count * 4)
    throw ImageIoError(path + ": PFM file is truncated");
  bool swap = (scale < 0) != (std::endian::native == std::endian::little);
  Image image(static_cast<int>(width), static_cast<int>(height));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        size_t i = (static_cast<size_t>(image.height() - 1 - y) * image.width() + x) * channels +
                   (channels == 3 ? c : 0);
        uint32_t word;
        std::memcpy(&word, &bytes[offset + 4 * i], 4);
        if (swap) word = __builtin_bswap32(word);
        image.at(x, y)[c] = std::bit_cast<float>(word);
      }
  return image;
}

Image read_exr(const std::string& path) {
  float* rgba = nullptr;
  int width = 0, height = 0;
  const char* err = nullptr;
  if (LoadEXR(&rgba, &width, &height, path.c_str(), &err) != TINYEXR_SUCCESS) {
    std::string why = path + ": EXR: " + (err ? err : "cannot read");
    if (err) FreeEXRErrorMessage(err);
    throw ImageIoError(why);
  }
  Image image(width, height);
  for (size_t i = 0; i < image.pixel_count(); ++i)
    image.pixels()[i] = Rgb(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]);
  std::free(rgba);
  return image;
}

Image read_image(const std::string& path) {
  std::string ext = lower_extension(path);
  if (ext == ".pfm") return read_pfm(path);
  if (ext == ".exr") return read_exr(path);
  throw ImageIoError(path + ": cannot read '" + ext + "' images (use .pfm or .exr)");
}

}  // namespace ris
