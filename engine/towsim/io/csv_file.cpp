#include "towsim/io/csv_file.hpp"

#include <sstream>
#include <stdexcept>

#include "towsim/io/bounded_file.hpp"

namespace towsim::io {

std::vector<CsvLine> read_csv_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  const BoundedFile f = read_bounded_file(path, max_bytes, what);
  if (!f.problem.empty()) throw std::runtime_error(path + ": " + f.problem);
  std::vector<CsvLine> lines;
  std::istringstream in(f.text);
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
