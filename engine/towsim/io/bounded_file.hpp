// The files that users name (configurations, waypoint lists, the sea-trials data) are read whole, and only
// from a regular file of bounded size: /dev/zero or a FIFO would never end, a directory reads as empty.
// The callers wrap the problem in their own errors (config::ConfigError with the key that named the
// file, std::runtime_error with the path).
#pragma once
#include <cstdint>
#include <string>

namespace towsim::io {

struct BoundedFile {
  std::string text;     ///< the whole file, when it was read
  std::string problem;  ///< why it was not, or empty
};

/// `what` names the kind of file in the problem: "configuration file" gives "cannot open the
/// configuration file (not found)" and "file is N bytes; configuration files are limited to M bytes".
BoundedFile read_bounded_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

}  // namespace towsim::io
