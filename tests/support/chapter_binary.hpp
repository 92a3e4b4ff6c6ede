// chapter_binary: what the chapter tests need to run a chapter program as a user would — its path
// in <build>/bin, its exit status with the output silenced, and a file's whole text.
#pragma once

#include <string>

namespace ris::test {

// <build>/bin/NAME.
std::string bin(const std::string& name);
// Runs a shell command with stdout and stderr discarded; its exit status, or -1 if it did not exit.
int run(const std::string& cmd);
// The whole content of a file ("" when it cannot be read).
std::string slurp(const std::string& path);

}  // namespace ris::test
