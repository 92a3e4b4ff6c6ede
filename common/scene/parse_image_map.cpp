// parse_image_map: image_map { [png|jpeg] "file" gamma G|srgb map_type 0|1|2 interpolate 2|4 once
// filter all F transmit all T } (POV-Ray 3.4.6.1.5). The file is found as #include's is
// (Parser::find_input_file): the folder of the file that names it, then the include path (a name without extension also with .png, .jpg,
// .jpeg); each file is decoded once per scene and gamma, and shared.
// Other image formats, palette entries (filter N F), bicubic interpolation (3) and map types 3, 5
// and 7 are refused; interpolate 0 is an error, as in POV-Ray 3.7 (no interpolate: the nearest texel).
#include <cmath>
#include <filesystem>
#include <set>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
const std::set<std::string>& refused_formats() {
  static const std::set<std::string> k = {"gif", "tga", "iff", "ppm", "pgm", "tiff", "bmp", "pot", "sys", "exr", "hdr", "function"};
  return k;
}
}  // namespace

void Parser::parse_image_map(Pattern& pat) {
  namespace fs = std::filesystem;
  pat.kind = Pattern::Kind::ImageMap;
  expect_punct("{", "after image_map");
  ImageMap m;
  double gamma = kGammaOfFile;  // as the file says, POV-Ray 3.7's default
  if (peek().kind == Token::Kind::Ident && refused_formats().count(peek().text))
    fail(peek().pos, "image_map format '" + peek().text + "' is outside the ris subset (png, jpeg)");
  std::string format;  // "": named by the file
  if (peek().is_ident("png") || peek().is_ident("jpeg")) format = take().text;
  const SourcePos file_pos = peek().pos;
  const std::string name = parse_string("the image_map file name", true);
  for (;;) {
    if (accept_punct("}")) break;
    const Token k = expect_ident("an image_map item or '}'");
    const std::string& w = k.text;
    if (w == "once") {
      m.once = true;
    } else if (w == "map_type") {
      const SourcePos at = peek().pos;
      const double t = parse_float("map_type");
      if (t != 0.0 && t != 1.0 && t != 2.0)
        fail(at, "image_map map_type must be 0 (planar), 1 (spherical) or 2 (cylindrical) in ris");
      m.mapping = static_cast<ImageMap::Mapping>(static_cast<int>(t));
    } else if (w == "interpolate") {
      const SourcePos at = peek().pos;
      const double i = parse_float("interpolate");
      if (i == 3.0) fail(at, "image_map interpolate 3 (bicubic) is outside the ris subset (2, 4)");
      if (i != 2.0 && i != 4.0) fail(at, "invalid image_map interpolate value: 2 (bilinear) or 4 (normalised distance)");
      m.interpolation = static_cast<ImageMap::Interpolation>(static_cast<int>(i));
    } else if (w == "filter" || w == "transmit") {
      if (!peek().is_ident("all"))
        fail(peek().pos, "image_map " + w + " of a palette entry is outside the ris subset (use " + w + " all)");
      take();
      (w == "filter" ? m.filter_all : m.transmit_all) = static_cast<float>(parse_float(w.c_str()));
    } else if (w == "gamma") {
      if (peek().is_ident("srgb")) {
        take();
        gamma = kGammaSrgb;
      } else {
        const SourcePos at = peek().pos;
        gamma = parse_float("gamma");
        if (!(gamma > 0.0)) fail(at, "image_map gamma must be positive (or srgb)");
      }
    } else if (w == "premultiplied") {
      fail(k.pos, "image_map premultiplied is outside the ris subset (alpha is read as not premultiplied)");
    } else {
      fail(k.pos, "unknown image_map item " + describe(k));
    }
  }
  // A name without an extension is also tried with its format's extensions (any of them without one).
  std::vector<std::string> names = {name};
  if (fs::path(name).extension().empty()) {
    if (format != "jpeg") names.push_back(name + ".png");
    if (format != "png") names.push_back(name + ".jpg"), names.push_back(name + ".jpeg");
  }
  std::string not_a_file;
  const fs::path p = find_input_file(names, file_pos, "image_map file", &not_a_file);
  if (p.empty()) {
    if (!not_a_file.empty()) fail(file_pos, "image_map file " + not_a_file + ", not a file to read");
    fail(file_pos, "image_map file '" + name +
                       "' not found (searched the folder of the file that names it, then the include path)");
  }
  std::error_code ec;
  auto& cached = images_[{fs::absolute(p, ec).lexically_normal().string(), gamma}];
  if (!cached) {
    // The decoded texels (and stb_image's 8-bit copy) under the scene-size guard, read from the
    // header before anything is allocated.
    int w = 0, h = 0;
    if (image_file_size(p.string(), &w, &h)) {
      const double mib = double(w) * double(h) * double(sizeof(Rgbft) + 4) / double(1 << 20);
      if (mib > double(options_.max_file_mib))
        fail(file_pos, file_size_message("image_map file " + p.string() + " of " + std::to_string(w) + " x " +
                                             std::to_string(h) + " texels, decoded to " +
                                             std::to_string(static_cast<long long>(std::ceil(mib))) + " MiB,",
                                         options_.max_file_mib));
    }
    std::string error;
    cached = decode_image_file(p.string(), gamma, &error);
    if (!cached) fail(file_pos, error);
  }
  m.image = cached;
  pat.image = std::make_shared<const ImageMap>(m);
}

}  // namespace ris::sdl
