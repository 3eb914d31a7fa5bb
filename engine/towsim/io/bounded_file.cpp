#include "towsim/io/bounded_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace towsim::io {

BoundedFile read_bounded_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  namespace fs = std::filesystem;
  BoundedFile f;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {  // a symbolic link loop, a folder not searchable
    f.problem = "cannot open the " + what + " (" + ec.message() + ")";
    return f;
  }
  if (!fs::exists(st)) {
    f.problem = "cannot open the " + what + " (not found)";
    return f;
  }
  if (!fs::is_regular_file(st)) {
    f.problem = "not a regular file";
    return f;
  }
  const auto size = fs::file_size(path, ec);
  if (ec) {
    f.problem = "cannot read the file size: " + ec.message();
    return f;
  }
  if (size > max_bytes) {
    f.problem = "file is " + std::to_string(size) + " bytes; " + what + "s are limited to " + std::to_string(max_bytes) +
                " bytes";
    return f;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    f.problem = "cannot open the " + what;
    return f;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  f.text = ss.str();
  return f;
}

}  // namespace towsim::io
