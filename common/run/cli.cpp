#include "common/run/cli.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <thread>
#include <type_traits>

#include "common/image/image_io.hpp"

namespace ris {

namespace fs = std::filesystem;

int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

namespace {

std::string strip_dashes(std::string name) {
  size_t i = 0;
  while (i < name.size() && i < 2 && name[i] == '-') ++i;
  return name.substr(i);
}

// Parses all of `text` as a number; false on trailing characters, overflow or an empty string.
template <typename T>
bool parse_number(const std::string& text, T* value) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, *value);
  return ec == std::errc() && ptr == last && first != last;
}

template <typename T>
std::string number_text(T x) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  return std::string(buf, end);
}

template <typename T>
std::string range_text(T min, T max) {
  return "[" + number_text(min) + ", " + number_text(max) + "]";
}

// A value parser for a number in [min, max]; `kind` names what is expected ("an integer").
template <typename T>
Cli::ValueParser number_parser(T* out, T min, T max, const char* kind) {
  return [=](const std::string& text) -> std::string {
    T v{};
    bool ok = parse_number(text, &v);
    if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(v);
    if (!ok) return "'" + text + "' is not " + kind;
    if (v < min || v > max) return "'" + text + "' is outside " + range_text(min, max);
    *out = v;
    return "";
  };
}

// True when a and b name the same file (an existing one, or the same path once normalised).
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}


}  // namespace

std::string check_output_path(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (path.empty()) return option + ": empty file name";
  if (path.back() == '/' || fs::is_directory(path, ec)) return option + " " + path + ": is a directory";
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return option + " " + path + ": directory " + parent.string() + " does not exist";
  return "";
}

Cli::Cli(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

Cli::Option* Cli::find(const std::string& name) {
  for (Option& o : options_)
    if (o.name == name) return &o;
  return nullptr;
}

void Cli::add(Option option) {
  option.name = strip_dashes(option.name);
  if (find(option.name) != nullptr) {
    std::fprintf(stderr, "%s: internal error: option --%s declared twice\n", program_.c_str(),
                 option.name.c_str());
    std::abort();
  }
  options_.push_back(std::move(option));
}

void Cli::add_flag(std::string name, bool* out, std::string help) {
  add(Option{std::move(name), "", std::move(help), {}, out});
}

void Cli::add_custom(std::string name, std::string metavar, std::string help, ValueParser parse,
                     bool repeatable) {
  Option o{std::move(name), std::move(metavar), std::move(help), std::move(parse)};
  o.repeatable = repeatable;
  add(std::move(o));
}

void Cli::add_int(std::string name, int* out, std::string help, int min, int max) {
  add_custom(std::move(name), "N", std::move(help), number_parser(out, min, max, "an integer"));
}

void Cli::add_uint32(std::string name, uint32_t* out, std::string help, uint32_t min, uint32_t max) {
  add_custom(std::move(name), "N", std::move(help),
             number_parser(out, min, max, "a non-negative integer"));
}

void Cli::add_uint64(std::string name, uint64_t* out, std::string help) {
  add_custom(std::move(name), "N", std::move(help),
             number_parser(out, uint64_t{0}, ~uint64_t{0}, "a non-negative 64-bit integer"));
}

void Cli::add_double(std::string name, double* out, std::string help, double min, double max) {
  add_custom(std::move(name), "X", std::move(help), number_parser(out, min, max, "a finite number"));
}

void Cli::add_float(std::string name, float* out, std::string help, float min, float max) {
  add_custom(std::move(name), "X", std::move(help), number_parser(out, min, max, "a finite number"));
}

void Cli::add_string(std::string name, std::string* out, std::string help) {
  add_custom(std::move(name), "TEXT", std::move(help), [=](const std::string& text) -> std::string {
    *out = text;
    return "";
  });
}

void Cli::add_string_list(std::string name, std::vector<std::string>* out, std::string help) {
  add_custom(
      std::move(name), "TEXT", std::move(help),
      [=](const std::string& text) -> std::string {
        out->push_back(text);
        return "";
      },
      true);
}

void Cli::add_choice(std::string name, std::vector<std::string> choices, std::string* out,
                     std::string help) {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : "|") + c;
  add_custom(std::move(name), list, std::move(help), [=](const std::string& text) -> std::string {
    if (std::find(choices.begin(), choices.end(), text) == choices.end())
      return "'" + text + "' is not one of " + list;
    *out = text;
    return "";
  });
}

void Cli::add_positional(std::string name, std::string* out, std::string help) {
  positionals_.push_back(Positional{std::move(name), std::move(help), out});
}

void Cli::add_check(std::function<std::string()> check) { checks_.push_back(std::move(check)); }

void Cli::add_render_options(RenderOptions* o) {
  add_custom("size", "WxH", "image size (default 320x240)", [o](const std::string& text) -> std::string {
    size_t x = text.find('x');
    int w = 0, h = 0;
    if (x == std::string::npos || !parse_number(text.substr(0, x), &w) ||
        !parse_number(text.substr(x + 1), &h))
      return "'" + text + "' is not of the form WxH, e.g. 320x240";
    if (w < 1 || h < 1 || w > 65536 || h > 65536) return "'" + text + "': each side must be in [1, 65536]";
    o->width = w;
    o->height = h;
    return "";
  });
  add_uint32("spp", &o->spp, "samples per pixel (default 16; with --time an upper bound)", 1, 1u << 30);
  add_double("time", &o->time_budget, "render progressively until SECONDS of wall clock are spent", 0,
             1e7);
  add_uint64("seed", &o->seed, "the image is a pure function of (scene, options, seed)");
  add_int("threads", &o->threads, "worker threads (default: all cores)", 0, 4096);
  add_string_list("out", &o->outputs, "output image, repeatable: .png (sRGB) .exr .pfm .hdr (linear)");
  add_string("ref", &o->reference, "linear reference image (.exr/.pfm) for the error metrics");
  add_string("stats", &o->stats, "machine-readable stats JSON");
  add_flag("quiet", &o->quiet, "no progress bar");
  add_string_list("include", &o->include_dirs, "directory searched by #include, repeatable");
  add_uint32("max-scene-size", &o->max_scene_mib,
             "the largest scene, include or decoded image_map file in MiB (default 1024, a guard against runaway input)", 1,
             1u << 20);
  add_positional("SCENE.pov", &o->scene, "the scene in the POV-Ray 3.7 SDL subset");
  add_check([this, o]() -> std::string {
    o->spp_given = given("spp");
    if (!o->reference.empty()) {
      std::string ext = lower_extension(o->reference);
      if (ext != ".exr" && ext != ".pfm") return "--ref " + o->reference + ": must be .exr or .pfm";
      std::error_code ec;
      if (!fs::is_regular_file(o->reference, ec)) return "--ref " + o->reference + ": no such file";
    }
    std::vector<std::string> written = o->outputs;
    if (!o->stats.empty()) written.push_back(o->stats);
    for (size_t i = 0; i < written.size(); ++i) {
      const std::string& path = written[i];
      bool is_stats = !o->stats.empty() && i + 1 == written.size();
      const char* option = is_stats ? "--stats" : "--out";
      if (std::string e = check_output_path(option, path); !e.empty()) return e;
      std::string ext = lower_extension(path);
      if (!is_stats && ext != ".png" && ext != ".exr" && ext != ".pfm" && ext != ".hdr")
        return std::string("--out ") + path + ": unknown extension (use .png .exr .pfm .hdr)";
      if (!o->scene.empty() && same_file(path, o->scene))
        return std::string(option) + " " + path + ": is the input scene";
      if (!o->reference.empty() && same_file(path, o->reference))
        return std::string(option) + " " + path + ": is the reference image";
      for (size_t j = 0; j < i; ++j)
        if (same_file(path, written[j])) return std::string(option) + " " + path + ": given twice";
    }
    return "";
  });
}

void Cli::add_light_selection(RenderOptions* o) {
  add_choice("light-selection", {"power", "uniform"}, &o->light_selection,
             "how a light is chosen: in proportion to its power (default) or uniformly");
}

bool Cli::given(const std::string& name) const {
  std::string n = strip_dashes(name);
  for (const Option& o : options_)
    if (o.name == n) return o.seen;
  return false;
}

std::string Cli::usage() const {
  std::string u = "usage: " + program_ + " [options]";
  for (const Positional& p : positionals_) u += " " + p.name;
  u += "\n" + summary_ + "\n";
  if (!positionals_.empty()) u += "\narguments:\n";
  for (const Positional& p : positionals_) u += "  " + p.name + "\n      " + p.help + "\n";
  u += "\noptions:\n";
  for (const Option& o : options_) {
    u += "  --" + o.name + (o.metavar.empty() ? "" : " " + o.metavar) + "\n      " + o.help;
    u += std::string(o.repeatable ? " (repeatable)" : "") + "\n";
  }
  u += "  --help\n      show this help and exit\n";
  return u;
}

Cli::Status Cli::try_parse(const std::vector<std::string>& args, std::string* message) {
  auto fail = [&](const std::string& what) {
    *message = program_ + ": error: " + what + "\n(see " + program_ + " --help)";
    return Status::Error;
  };
  size_t next_positional = 0;
  bool only_positionals = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (only_positionals || arg.size() < 2 || arg.compare(0, 2, "--") != 0) {
      if (arg.size() >= 2 && arg[0] == '-' && !only_positionals)
        return fail("unknown option '" + arg + "' (options start with --)");
      if (next_positional == positionals_.size()) return fail("unexpected argument '" + arg + "'");
      *positionals_[next_positional++].out = arg;
      continue;
    }
    if (arg == "--") {
      only_positionals = true;
      continue;
    }
    if (arg == "--help") {
      *message = usage();
      return Status::Help;
    }
    std::string name = arg.substr(2), value;
    size_t eq = name.find('=');
    bool has_value = eq != std::string::npos;
    if (has_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    Option* o = find(name);
    if (o == nullptr) return fail("unknown option '--" + name + "'");
    if (o->seen && !o->repeatable) return fail("option '--" + name + "' given twice");
    o->seen = true;
    if (!o->parse) {
      if (has_value) return fail("option '--" + name + "' takes no value");
      *o->flag = true;
      continue;
    }
    if (!has_value) {
      if (i + 1 == args.size()) return fail("option '--" + name + "' needs a value " + o->metavar);
      value = args[++i];
    }
    if (std::string e = o->parse(value); !e.empty()) return fail("--" + name + ": " + e);
  }
  if (next_positional < positionals_.size())
    return fail("missing argument " + positionals_[next_positional].name);
  for (const auto& check : checks_)
    if (std::string e = check(); !e.empty()) return fail(e);
  return Status::Ok;
}

void Cli::parse(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string message;
  switch (try_parse(args, &message)) {
    case Status::Ok:
      return;
    case Status::Help:
      std::fputs(message.c_str(), stdout);
      std::exit(0);
    case Status::Error:
      std::fprintf(stderr, "%s\n", message.c_str());
      std::exit(2);
  }
}

}  // namespace ris
