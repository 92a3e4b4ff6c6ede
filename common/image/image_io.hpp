// image_io: image files. Writers for PNG (8-bit sRGB, clamped: the display image), and for linear
// radiance HDR (Radiance RGBE, via stb_image_write), PFM (32-bit float) and EXR (32-bit float, via
// tinyexr); readers for PFM and EXR. Every file is written to a temporary name in the same
// directory and renamed, so a failed or interrupted run never leaves a half-written file.
// All functions throw ImageIoError with a message naming the file.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/image/image.hpp"

namespace ris {

struct ImageIoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes by the extension of `path` (.png .hdr .pfm .exr, any case).
void write_image(const std::string& path, const Image& image);
void write_png(const std::string& path, const Image& image);
void write_hdr(const std::string& path, const Image& image);
void write_pfm(const std::string& path, const Image& image);
void write_exr(const std::string& path, const Image& image);

// Reads a linear image by extension (.pfm or .exr). PFM: colour "PF" or grey "Pf", either byte
// order. EXR: as tinyexr's LoadEXR reads it (RGB(A); alpha is dropped).
Image read_image(const std::string& path);
Image read_pfm(const std::string& path);
Image read_exr(const std::string& path);

// The extension of `path` in lower case, with the dot (".exr"); "" when there is none.
std::string lower_extension(const std::string& path);

// Output files written together, all or none. add() writes one to a temporary name in its
// directory (`write` is called with that name and returns false or throws on failure); commit()
// renames them all into place. When an add() fails (ImageIoError, its temporary removed), when a
// rename fails, or when the set is destroyed uncommitted, every temporary is removed, files
// already renamed by that commit are removed again, and no other file of the set is touched: a
// failed run leaves none of its outputs. A `path` that is a device or a FIFO (/dev/null,
// /dev/full) is written in place at add(), never replaced.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  void add(const std::string& path, const std::function<bool(const std::string&)>& write);
  void add_bytes(const std::string& path, const std::string& bytes);
  void add_image(const std::string& path, const Image& image);  // by extension, as write_image
  void commit();

 private:
  struct Staged {
    std::string path, tmp;
  };
  void discard();
  std::vector<Staged> staged_;
};

// One file through OutputFiles: written to a temporary name, renamed into place (or in place for a
// device), ImageIoError on any failure with nothing left behind.
void write_file_atomically(const std::string& path, const std::function<bool(const std::string&)>& write);
// Writes `bytes` to `path` through write_file_atomically.
void write_bytes_atomically(const std::string& path, const std::string& bytes);

}  // namespace ris
