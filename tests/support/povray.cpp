// povray: see povray.hpp.
#include "tests/support/povray.hpp"

#include <tinyexr.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>

namespace ris::testing {

ExrImage read_exr(const std::string& path) {
  float* data = nullptr;
  const char* err = nullptr;
  ExrImage image;
  int status = LoadEXR(&data, &image.width, &image.height, path.c_str(), &err);
  if (status != TINYEXR_SUCCESS) {
    std::string message = path + ": cannot read EXR: " + (err ? err : "unknown error");
    if (err) FreeEXRErrorMessage(err);
    throw std::runtime_error(message);
  }
  image.rgba.assign(data, data + 4 * static_cast<size_t>(image.width) * image.height);
  std::free(data);
  return image;
}

std::vector<std::string> PovrayRun::problems() const {
  std::vector<std::string> found;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("user configuration file") != std::string::npos) continue;
    if (line.find("Warning Stream") != std::string::npos) continue;
    if (line.find("Error") != std::string::npos || line.find("Warning") != std::string::npos ||
        line.find("Possible") != std::string::npos) {
      found.push_back(line);
    }
  }
  return found;
}

namespace {

// Single quotes for /bin/sh, with embedded quotes escaped.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

PovrayRun run_povray(const std::string& scene, const std::string& exr, int width, int height,
                     const std::string& extra) {
  std::string log_path = exr + ".log";
  std::ostringstream cmd;
  cmd << "povray -D -V +WT1 +W" << width << " +H" << height << " " << shell_quote("+L" + scenes_dir())
      << " +FE " << shell_quote("+O" + exr) << " " << extra << " " << shell_quote(scene) << " > "
      << shell_quote(log_path) << " 2>&1";
  std::remove(exr.c_str());
  PovrayRun run;
  int status = std::system(cmd.str().c_str());
  run.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  std::ifstream log(log_path);
  std::stringstream text;
  text << log.rdbuf();
  run.log = "$ " + cmd.str() + "\n" + text.str();
  return run;
}

std::string write_test_file(const std::string& name, const std::string& text) {
  std::string path = std::string(RIS_TEST_OUTPUT_DIR) + "/" + name;
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
  return path;
}

std::string scenes_dir() { return std::string(RIS_SOURCE_DIR) + "/scenes"; }

}  // namespace ris::testing
