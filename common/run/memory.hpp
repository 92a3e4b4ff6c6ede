// memory: what this process may allocate, for the estimate a render checks before it allocates its
// films (common/run/chapter_run.hpp): the machine's physical memory, or less when an address-space
// limit (ulimit -v) or the control group's memory.max (a container) says so.
#pragma once

#include <string>

namespace ris {

// The smallest of physical memory, RLIMIT_AS and cgroup v2 memory.max (those that are set), in bytes.
double memory_limit_bytes();

// "512 MiB", "3.2 GiB", "41 TiB": a size for messages (binary units, two or three digits).
std::string bytes_text(double bytes);

}  // namespace ris
