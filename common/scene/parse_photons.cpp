// parse_photons: photons { } in global_settings, a light_source and an object (POV-Ray 3.7's
// photon-map settings, parse.cpp). They steer POV-Ray's photon-map estimate of caustics; ris's path
// tracers reach caustics by their own estimators (light paths through specular chains), so the block
// is read item by item with POV-Ray's grammar, its numbers checked, and left out with one warning.
// An item POV-Ray does not accept in that place is an error, as in POV-Ray.
#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

void Parser::parse_photons(const Token& kw, PhotonsIn where) {
  expect_punct("{", "after photons");
  const char* items = where == PhotonsIn::Global
                          ? "spacing, count, gather, media, jitter, max_trace_level, adc_bailout, save_file, "
                            "load_file, autostop, expand_thresholds, radius"
                      : where == PhotonsIn::Light ? "refraction, reflection, area_light"
                                                  : "target, refraction, reflection, pass_through, collect";
  auto optional_float = [this](const char* what) {
    if (at_float_start()) parse_float(what);
  };
  while (!accept_punct("}")) {
    const Token k = expect_ident("a photons item");
    const std::string& w = k.text;
    if (where != PhotonsIn::Global && (w == "refraction" || w == "reflection")) {
      parse_float(w.c_str());
    } else if (where == PhotonsIn::Light && w == "area_light") {
    } else if (where == PhotonsIn::Object && (w == "target" || w == "pass_through" || w == "collect")) {
      optional_float(w.c_str());
    } else if (where == PhotonsIn::Global && (w == "spacing" || w == "jitter" || w == "autostop" ||
                                              w == "adc_bailout")) {
      parse_float(w.c_str());
    } else if (where == PhotonsIn::Global && (w == "count" || w == "max_trace_level")) {
      parse_count(w.c_str(), 0, 1L << 31);
    } else if (where == PhotonsIn::Global && (w == "gather" || w == "expand_thresholds")) {
      const double first = w == "gather" ? static_cast<double>(parse_count("gather's minimum", 0, 1L << 31))
                                         : parse_non_negative("expand_thresholds' tolerance");
      skip_comma();
      const SourcePos second_at = peek().pos;
      const double second = static_cast<double>(parse_count(w == "gather" ? "gather's maximum" : "expand_thresholds' count",
                                                            0, 1L << 31));
      if (w == "gather" && second > 0.0 && first > second)
        fail(second_at, "gather's minimum must not exceed its maximum");
    } else if (where == PhotonsIn::Global && w == "media") {
      parse_count("media's maximum steps", 0, 1L << 31);
      skip_comma();
      if (at_float_start()) {
        const SourcePos at = peek().pos;
        if (!(parse_float("media's spacing factor") > 0.0)) fail(at, "media's spacing factor must be positive");
      }
    } else if (where == PhotonsIn::Global && (w == "save_file" || w == "load_file")) {
      parse_string(w.c_str(), true);
    } else if (where == PhotonsIn::Global && w == "radius") {
      for (int i = 0; i < 4 && at_float_start(); ++i) {
        parse_float("radius");
        skip_comma();
      }
    } else {
      fail(k.pos, "unknown photons item " + describe(k) + " (here: " + items + ")");
    }
  }
  warn_once("photons", kw.pos,
            "photons { } skipped: ris's path tracers reach caustics by their own estimators, "
            "without POV-Ray's photon map");
}

}  // namespace ris::sdl
