#include "towsim/io/csv_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace towsim::io {

std::vector<CsvLine> read_csv_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw std::runtime_error(path + ": cannot open the " + what + " (not found)");
  if (!std::filesystem::is_regular_file(st)) throw std::runtime_error(path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > max_bytes)
    throw std::runtime_error(path + ": " + (ec ? "cannot read its size" : std::to_string(size) + " bytes") + "; " + what +
                             "s are limited to " + std::to_string(max_bytes) + " bytes");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the " + what);
  std::vector<CsvLine> lines;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
    if (line.empty() || line[0] == '#') continue;
    CsvLine l{no, line, {}};
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) l.cells.push_back(cell);
    lines.push_back(std::move(l));
  }
  return lines;
}

}  // namespace towsim::io
