// cli: a small command-line parser and the render options every chapter shares (DESIGN.md § Command line).
//
//   ris::RenderOptions opt;
//   ris::Cli cli("ch03_area_lights", "Soft shadows: area vs solid-angle light sampling.");
//   cli.add_choice("light-sampling", {"area", "solid-angle"}, &mode, "how the light is sampled");
//   cli.add_render_options(&opt);          // --size --spp --time --seed --threads --out --ref --stats ...
//   cli.add_light_selection(&opt);         // --light-selection, in the chapters that sample lights
//   cli.parse(argc, argv);                 // --help: usage on stdout, exit 0; bad input: exit 2
//
// Options are written `--name VALUE` or `--name=VALUE`; a flag takes no value. Every bad option or
// value gives one line "PROGRAM: error: what is wrong" on stderr and exit status 2, before anything
// is rendered or written. Names may be given with or without the leading "--".
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ris {

// The options shared by every chapter that renders. Filled by Cli::add_render_options.
struct RenderOptions {
  int width = 320, height = 240;
  uint32_t spp = 16;         // samples per pixel; with --time an upper bound only if given explicitly
  bool spp_given = false;    // --spp appeared on the command line
  double time_budget = 0;    // seconds of wall clock; > 0 means progressive rendering
  uint64_t seed = 1;
  int threads = 0;           // 0: all cores
  std::vector<std::string> outputs;  // --out, repeatable; format by extension (.png .exr .pfm .hdr)
  std::string reference;     // --ref: linear reference image (.exr or .pfm)
  std::string stats;         // --stats: the stats JSON file
  std::string scene;         // the positional SCENE.pov
  bool quiet = false;
  std::vector<std::string> include_dirs;  // --include DIR, repeatable: search path for #include
  uint32_t max_scene_mib = 1024;          // --max-scene-size: the largest scene or include file
  // --light-selection power|uniform, for the chapters that sample lights (Cli::add_light_selection;
  // ChapterRun::load_lights builds the lights with it).
  std::string light_selection = "power";
};

// The thread count actually used: `requested`, or all hardware threads when it is 0.
int resolve_thread_count(int requested);

// "" when `path` may be written as a new output file, else what is wrong with it ("--stats out/:
// is a directory"): for programs that check an output path of their own before working.
std::string check_output_path(const std::string& option, const std::string& path);

class Cli {
 public:
  Cli(std::string program, std::string summary);

  // A parser for one option value: returns an empty string when `text` is good, else what is wrong.
  using ValueParser = std::function<std::string(const std::string& text)>;

  void add_flag(std::string name, bool* out, std::string help);
  void add_int(std::string name, int* out, std::string help, int min, int max);
  void add_uint32(std::string name, uint32_t* out, std::string help, uint32_t min, uint32_t max);
  void add_uint64(std::string name, uint64_t* out, std::string help);
  void add_float(std::string name, float* out, std::string help, float min, float max);
  void add_double(std::string name, double* out, std::string help, double min, double max);
  void add_string(std::string name, std::string* out, std::string help);
  void add_string_list(std::string name, std::vector<std::string>* out, std::string help);  // repeatable
  void add_choice(std::string name, std::vector<std::string> choices, std::string* out, std::string help);
  // Any other kind of value; `metavar` names it in the usage ("WxH").
  void add_custom(std::string name, std::string metavar, std::string help, ValueParser parse,
                  bool repeatable = false);
  // A required positional argument, e.g. SCENE.pov (in order of declaration).
  void add_positional(std::string name, std::string* out, std::string help);
  // A check run after all arguments were read: returns "" or the error message.
  void add_check(std::function<std::string()> check);

  // --size --spp --time --seed --threads --out --ref --stats --quiet --include, the positional
  // SCENE.pov, and the checks of DESIGN.md: an --out path must have a known extension, must not be
  // a directory and must not be the scene or the reference; --ref must be .exr or .pfm and exist.
  void add_render_options(RenderOptions* out);
  // --light-selection power|uniform into out->light_selection: how a chapter that samples lights
  // chooses one (common/lights/lights.hpp LightSelection).
  void add_light_selection(RenderOptions* out);

  enum class Status { Ok, Help, Error };
  // Parses without exiting: on Help, `message` is the usage; on Error, "PROGRAM: error: ...".
  Status try_parse(const std::vector<std::string>& args, std::string* message);
  // Parses argv[1..]: --help prints the usage on stdout and exits 0; an error goes to stderr, exit 2.
  void parse(int argc, char** argv);

  bool given(const std::string& name) const;  // did the option appear on the command line?
  std::string usage() const;
  const std::string& program() const { return program_; }

 private:
  struct Option {
    std::string name, metavar, help;
    ValueParser parse;  // empty for a flag
    bool* flag = nullptr;
    bool repeatable = false;
    bool seen = false;
  };
  struct Positional {
    std::string name, help;
    std::string* out;
  };
  Option* find(const std::string& name);
  void add(Option option);

  std::string program_, summary_;
  std::vector<Option> options_;
  std::vector<Positional> positionals_;
  std::vector<std::function<std::string()>> checks_;
};

}  // namespace ris
