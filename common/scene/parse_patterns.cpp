// parse_patterns: POV-Ray's continuous pigment patterns (gradient, wood, marble, agate, granite,
// bozo, ...; common/scene/patterns/) in pigment { }: the pattern's own parameters, its default
// colour map and wave, the modifiers that shape its value (turbulence, octaves, omega, lambda,
// frequency, phase, the waves, noise_generator, agate_turb), and the mean colour the material keeps.
#include <cmath>
#include <map>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
using patterns::Function;
using patterns::Wave;

struct PatternInfo {
  Function function;
  Wave wave;  // POV-Ray's default wave: triangle for marble, wood and the spirals
  std::vector<std::pair<double, DVec3>> default_map;
};

// POV-Ray 3.7's default colour maps (docs/povray-patterns.md § 7); black to white else.
const std::map<std::string, PatternInfo>& continuous_patterns() {
  static const std::vector<std::pair<double, DVec3>> gray = {{0.0, DVec3(0.0)}, {1.0, DVec3(1.0)}};
  static const std::vector<std::pair<double, DVec3>> bozo = {
      {0.4, {1, 1, 1}}, {0.4, {0, 1, 0}}, {0.6, {0, 1, 0}}, {0.6, {0, 0, 1}}, {0.8, {0, 0, 1}}, {0.8, {1, 0, 0}}};
  static const std::map<std::string, PatternInfo> k = {
      {"gradient", {Function::Gradient, Wave::Ramp, gray}},
      {"planar", {Function::Planar, Wave::Ramp, gray}},
      {"onion", {Function::Onion, Wave::Ramp, gray}},
      {"radial",
       {Function::Radial, Wave::Ramp, {{0.0, {0, 1, 1}}, {0.333, {1, 1, 0}}, {0.666, {1, 0, 1}}, {1.0, {0, 1, 1}}}}},
      {"leopard", {Function::Leopard, Wave::Ramp, gray}},
      {"spiral1", {Function::Spiral1, Wave::Triangle, gray}},
      {"spiral2", {Function::Spiral2, Wave::Triangle, gray}},
      {"bozo", {Function::Bozo, Wave::Ramp, bozo}},
      {"spotted", {Function::Bozo, Wave::Ramp, bozo}},
      {"bumps", {Function::Bozo, Wave::Ramp, gray}},
      {"dents", {Function::Dents, Wave::Ramp, gray}},
      {"granite", {Function::Granite, Wave::Ramp, gray}},
      {"wrinkles", {Function::Wrinkles, Wave::Ramp, gray}},
      {"agate",
       {Function::Agate,
        Wave::Ramp,
        {{0.0, {1, 1, 1}}, {0.5, {0.95, 0.75, 0.5}}, {0.5, {0.9, 0.7, 0.5}}, {0.6, {0.9, 0.7, 0.4}},
         {0.6, {1.0, 0.7, 0.4}}, {1.0, {0.6, 0.3, 0.0}}}}},
      {"marble", {Function::Marble, Wave::Triangle, {{0.0, {0.9, 0.8, 0.8}}, {0.9, {0.9, 0.08, 0.08}}, {0.9, {0, 0, 0}}}}},
      {"wood", {Function::Wood, Wave::Triangle, {{0.6, {0.666, 0.312, 0.2}}, {0.6, {0.4, 0.1333, 0.066}}}}},
      {"ripples", {Function::Ripples, Wave::Ramp, gray}},
      {"waves", {Function::Waves, Wave::Ramp, gray}},
      {"crackle", {Function::Crackle, Wave::Ramp, gray}},
      {"mandel", {Function::Mandel, Wave::Ramp, gray}},
  };
  return k;
}

Color5 rgb5(const DVec3& c) { return {c.x, c.y, c.z, 0.0, 0.0}; }
}  // namespace

bool is_continuous_pattern(const std::string& w) { return continuous_patterns().count(w) > 0; }

void Parser::parse_continuous_pattern(Pattern& pat, const Token& kw) {
  const PatternInfo& info = continuous_patterns().at(kw.text);
  pat.kind = Pattern::Kind::Mapped;
  pat.scalar.function = info.function;
  pat.scalar.wave = info.wave;
  if (info.function == Function::Gradient) {
    const SourcePos at = peek().pos;
    const DVec3 axis = parse_vec3("the gradient direction");
    const double len = glm::length(axis);
    if (!(len > 0.0)) fail(at, "the gradient direction must not be zero");
    pat.scalar.axis = axis / len;
  } else if (info.function == Function::Spiral1 || info.function == Function::Spiral2) {
    pat.scalar.arms = static_cast<int>(parse_float("the spiral's number of arms"));
  } else if (info.function == Function::Mandel) {
    pat.scalar.mandel_iterations = static_cast<int>(parse_count("mandel's iterations", 0, 1000000));
  }
  for (const auto& [key, c] : info.default_map) {
    Pigment e;
    e.color = rgb5(c);
    pat.map.emplace_back(key, std::move(e));
  }
}

bool Parser::parse_pattern_modifier(Pattern& pat, const Token& k) {
  const std::string& w = k.text;
  patterns::ScalarPattern& s = pat.scalar;
  const bool mapped = pat.kind == Pattern::Kind::Mapped;
  if (w == "turbulence") {
    s.turbulence = parse_vec3("turbulence");
  } else if (w == "octaves") {
    s.octaves.octaves = std::clamp(static_cast<int>(parse_float("octaves")), 1, 10);  // POV-Ray's bounds
  } else if (w == "omega") {
    s.octaves.omega = static_cast<float>(parse_float("omega"));
  } else if (w == "lambda") {
    s.octaves.lambda = static_cast<float>(parse_float("lambda"));
  } else if (w == "agate_turb" && mapped && s.function == Function::Agate) {
    s.agate_turb = parse_float("agate_turb");
  } else if (mapped && s.function == Function::Crackle && (w == "form" || w == "metric" || w == "offset" || w == "solid")) {
    parse_crackle_modifier(s, k);
  } else if (mapped && s.function == Function::Mandel && (w == "exterior" || w == "interior" || w == "exponent")) {
    parse_mandel_modifier(s, k);
  } else if (!mapped && (w == "frequency" || w == "phase" || w == "noise_generator" || w == "poly_wave" ||
                         w == "triangle_wave" || w == "sine_wave" || w == "scallop_wave" || w == "cubic_wave")) {
    if (w == "frequency" || w == "phase" || w == "noise_generator" || (w == "poly_wave" && at_float_start()))
      parse_float(w.c_str());
    warn_once(w, k.pos, w + " on a checker, hexagon or brick pattern ignored: ris evaluates its cells as they are");
  } else if (w == "frequency") {
    s.frequency = parse_float("frequency");
  } else if (w == "phase") {
    s.phase = parse_float("phase");
  } else if (w == "noise_generator") {
    const SourcePos at = peek().pos;
    const double g = parse_float("noise_generator");
    if (g != 1.0 && g != 2.0 && g != 3.0) fail(at, "noise_generator must be 1, 2 or 3");
    s.generator = static_cast<patterns::NoiseGenerator>(static_cast<int>(g));
  } else if (w == "ramp_wave") {
    s.wave = Wave::Ramp;
  } else if (w == "triangle_wave") {
    s.wave = Wave::Triangle;
  } else if (w == "sine_wave") {
    s.wave = Wave::Sine;
  } else if (w == "scallop_wave") {
    s.wave = Wave::Scallop;
  } else if (w == "cubic_wave") {
    s.wave = Wave::Cubic;
  } else if (w == "poly_wave") {
    s.wave = Wave::Poly;
    if (at_float_start()) s.exponent = parse_float("poly_wave's exponent");
  } else {
    return false;
  }
  return true;
}

// The mean over the pattern of its map's colours: the map looked up at the values the pattern takes
// at 512 points of a low-discrepancy (R3) sequence over [-4, 4]^3 of its space, each entry at its
// own mean. Noise patterns have no closed-form mean; this is what the material keeps (its albedo
// for the estimators that use one number per material), the hit the local value.
Color5 sampled_map_mean(const Pattern& p) {
  constexpr int kPoints = 512;
  const double a1 = 0.8191725133961645, a2 = 0.6710436067037893, a3 = 0.5497004779019703;  // 1/phi_3^k
  Color5 m{};
  for (int i = 0; i < kPoints; ++i) {
    const DVec3 u(std::fmod(0.5 + a1 * i, 1.0), std::fmod(0.5 + a2 * i, 1.0), std::fmod(0.5 + a3 * i, 1.0));
    const double v = patterns::pattern_value(p.scalar, 8.0 * u - DVec3(4.0));
    std::vector<double> keys;
    for (const auto& e : p.map) keys.push_back(e.first);
    const patterns::MapLookup l = patterns::search_map(keys, v);
    const Color5& a = p.map[l.prev].second.color;
    const Color5& b = p.map[l.cur].second.color;
    Color5 c{};
    for (int k = 0; k < 5; ++k) c[k] = a[k] + (b[k] - a[k]) * l.w;
    for (int k = 0; k < 5; ++k) m[k] += c[k] / kPoints;
  }
  return m;
}

}  // namespace ris::sdl
