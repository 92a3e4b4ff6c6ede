// The Marp decks in slides/ read on their own: every image a deck shows (`![...](path)`,
// Marp's `![bg ...](path)` and `url(...)` in directives) is a file of the repository relative to
// the deck, outside the generated out/ and build directories, and every source path the text names
// (common/..., chapters/..., tests/..., tools/..., scenes/...) exists, so a formula's pointer to
// the function that implements it cannot go stale. The checker is tested on a broken deck first.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The image targets of a deck: Markdown images (the first token inside the parentheses, so a
// title after a space is not part of the path) and CSS url(...) in Marp directives.
std::vector<std::string> deck_images(const std::string& text) {
  std::vector<std::string> out;
  static const std::regex image(R"(!\[[^\]]*\]\(\s*<?([^)\s>]+)>?[^)]*\))");
  static const std::regex url(R"(url\(\s*['"]?([^'")\s]+)['"]?\s*\))");
  for (const auto* re : {&image, &url}) {
    for (std::sregex_iterator it(text.begin(), text.end(), *re), end; it != end; ++it)
      out.push_back((*it)[1]);
  }
  return out;
}

// Repository paths the text names: a top-level source directory, then path characters; a trailing
// '.' or ',' ends the sentence, not the path. "../common/x" and "build/bin/..." are not matched.
std::vector<std::string> deck_source_paths(const std::string& text) {
  std::vector<std::string> out;
  static const std::regex path(
      R"((^|[^A-Za-z0-9_./-])((common|chapters|tests|tools|scenes)/[A-Za-z0-9_./-]*))");
  for (std::sregex_iterator it(text.begin(), text.end(), path), end; it != end; ++it) {
    std::string p = (*it)[2];
    while (!p.empty() && (p.back() == '.' || p.back() == ',')) p.pop_back();
    out.push_back(p);
  }
  return out;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text of a cited source path: the file, or every file under the directory.
std::string source_text(const fs::path& path) {
  if (fs::is_regular_file(path)) return read_file(path);
  std::string all;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::recursive_directory_iterator(path))
      if (e.is_regular_file()) all += read_file(e.path()) + "\n";
  }
  return all;
}

bool has_word(const std::string& text, const std::string& word) {
  const auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const size_t end = at + word.size();
    if ((at == 0 || !is_word(text[at - 1])) && (end == text.size() || !is_word(text[end])))
      return true;
  }
  return false;
}

// The functions a deck names next to the file that implements them: on a line (outside fenced
// code) that cites `common/...` or `chapters/...` in backticks, every other backticked span that
// looks like code (`name`, `Type::member`, `call(Arg::X)`) must name words found in the files that
// line cites, so "`sample_phong_lobe` in `common/sampling.hpp`" fails once the function is renamed
// or moved. Returns the problems.
std::vector<std::string> cited_function_problems(const fs::path& root, const std::string& text) {
  std::vector<std::string> problems;
  static const std::regex span("`([^`]+)`");
  static const std::regex cited(R"((common|chapters)/[A-Za-z0-9_./-]*)");
  static const std::regex code(R"([A-Za-z_][A-Za-z0-9_]*(::[A-Za-z_][A-Za-z0-9_]*)*(\([^()]*\))?)");
  static const std::regex word("[A-Za-z_][A-Za-z0-9_]*");
  std::istringstream lines(text);
  bool fenced = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("```", 0) == 0) fenced = !fenced;
    if (fenced) continue;
    std::vector<std::string> paths, names;
    for (std::sregex_iterator it(line.begin(), line.end(), span), end; it != end; ++it) {
      const std::string inner = (*it)[1];
      if (std::regex_match(inner, cited)) {
        paths.push_back(inner);
      } else if (std::regex_match(inner, code)) {
        names.push_back(inner);
      }
    }
    if (paths.empty()) continue;
    std::string sources, cited_list;
    for (const auto& p : paths) {
      sources += source_text(root / p);
      cited_list += (cited_list.empty() ? "" : ", ") + p;
    }
    for (const auto& name : names) {
      for (std::sregex_iterator it(name.begin(), name.end(), word), end; it != end; ++it) {
        if (!has_word(sources, it->str()))
          problems.push_back("`" + name + "`: " + it->str() + " is not in " + cited_list);
      }
    }
  }
  return problems;
}

// What is wrong with a deck at deck_path (inside root) whose text is `text`; empty when all is
// well.
std::vector<std::string> deck_problems(const fs::path& root, const fs::path& deck_path,
                                       const std::string& text) {
  std::vector<std::string> problems;
  const fs::path root_abs = fs::weakly_canonical(root);
  for (const std::string& target : deck_images(text)) {
    if (target.find("://") != std::string::npos) {
      problems.push_back("remote image " + target + ": the deck must read offline");
      continue;
    }
    const fs::path resolved = fs::weakly_canonical(deck_path.parent_path() / target);
    const std::string rel = resolved.lexically_relative(root_abs).generic_string();
    if (rel.empty() || rel.rfind("..", 0) == 0) {
      problems.push_back("image " + target + " is outside the repository");
    } else if (rel.rfind("out/", 0) == 0 || rel.rfind("build", 0) == 0) {
      problems.push_back("image " + target + " is generated output (" + rel + "), not committed");
    } else if (!fs::is_regular_file(resolved)) {
      problems.push_back("image " + target + " does not exist (" + rel + ")");
    }
  }
  for (const std::string& p : deck_source_paths(text)) {
    if (!fs::exists(root / p)) problems.push_back("source path " + p + " does not exist");
  }
  for (const std::string& p : cited_function_problems(root, text)) problems.push_back(p);
  return problems;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

std::vector<fs::path> decks(const fs::path& slides) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(slides)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && e.path().extension() == ".md" && !name.empty() &&
        std::isdigit(name[0])) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("the deck checker finds missing figures and stale source paths", "[unit]") {
  const fs::path root = RIS_SOURCE_DIR;
  const fs::path deck = root / "slides" / "99_fixture.md";
  const std::string broken =
      "![w:300](figures/no_such_figure.png)\n"
      "![bg right](../out/report/ch00_monte_carlo/error_vs_samples.png)\n"
      "![x](https://example.com/a.png)\n"
      "---\nbackgroundImage: url('figures/missing_background.png')\n"
      "The warp is in `common/no_such_file.hpp`, the camera in common/camera/camera.cpp.\n"
      "`generate_ray`, `Film::no_such_member` in `common/camera/camera.hpp`, `common/image/film.hpp`.\n"
      "```\n`no_such_code` in `common/camera/camera.hpp`\n```\n";
  const auto problems = deck_problems(root, deck, broken);
  INFO(joined(problems));
  REQUIRE(problems.size() == 6);
  CHECK(problems[0] ==
        "image figures/no_such_figure.png does not exist (slides/figures/no_such_figure.png)");
  CHECK(problems[1].find("is generated output") != std::string::npos);
  CHECK(problems[2].find("remote image") != std::string::npos);
  CHECK(problems[3].find("missing_background.png does not exist") != std::string::npos);
  CHECK(problems[4] == "source path common/no_such_file.hpp does not exist");
  CHECK(problems[5] ==
        "`Film::no_such_member`: no_such_member is not in common/camera/camera.hpp, common/image/film.hpp");
  // The same text with existing targets is clean; a title after the path is not part of it.
  const std::string good =
      "![w:300](figures/ch01_cornell_area_64spp.png \"64 spp\")\ncommon/camera/camera.cpp, tests/.\n"
      "`Sampler::get_2d(SampleUse::Lens)` in `common/sampler.hpp`; `--spp` and `scenes/cornell_box.pov`.\n";
  CHECK(deck_problems(root, deck, good).empty());
}

TEST_CASE("every figure and source path a deck shows exists", "[unit]") {
  const fs::path root = RIS_SOURCE_DIR;
  const auto all = decks(root / "slides");
  REQUIRE(all.size() >= 2);
  size_t images = 0;
  for (const fs::path& deck : all) {
    const std::string text = read_file(deck);
    images += deck_images(text).size();
    const auto problems = deck_problems(root, deck, text);
    INFO(deck.filename().string() << ":\n" << joined(problems));
    CHECK(problems.empty());
    CHECK(text.rfind("---\nmarp: true", 0) == 0);  // a Marp deck: front matter first
  }
  CHECK(images > 0);  // the parser found the decks' figures at all
}

// The reference notes in docs/ are read the same way: every source path they name exists, and
// every function they name beside its file is in that file.
TEST_CASE("every source path and function the reference notes name exists", "[unit]") {
  const fs::path root = RIS_SOURCE_DIR;
  for (const char* note :
       {"docs/analytic-oracles.md", "docs/povray-semantics.md", "docs/lecture-map.md"}) {
    const fs::path path = root / note;
    const std::string text = read_file(path);
    const auto problems = deck_problems(root, path, text);
    INFO(note << ":\n" << joined(problems));
    CHECK(!deck_source_paths(text).empty());
    CHECK(problems.empty());
  }
}

// Each committed figure is reproducible: slides/figures/README.md, written by `./ris figures`
// (tools/figures.py), has its row with the command that renders it.
TEST_CASE("every committed figure has its command in slides/figures/README.md", "[unit]") {
  const fs::path figures = fs::path(RIS_SOURCE_DIR) / "slides" / "figures";
  const std::string table = read_file(figures / "README.md");
  REQUIRE(!table.empty());
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(figures)) {
    if (e.path().extension() != ".png") continue;
    ++n;
    const std::string row = "| `" + e.path().filename().string() + "` |";
    INFO(row);
    const size_t at = table.find(row);
    REQUIRE(at != std::string::npos);
    const std::string line = table.substr(at, table.find('\n', at) - at);
    CHECK((line.find("build/bin/") != std::string::npos ||
           line.find("tools/showcase.py") != std::string::npos));
  }
  CHECK(n > 0);
}
