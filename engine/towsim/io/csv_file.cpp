#include "towsim/io/csv_file.hpp"

#include <sstream>
#include <stdexcept>

#include "towsim/io/bounded_file.hpp"

namespace towsim::io {

std::vector<CsvLine> read_csv_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  const BoundedFile f = read_bounded_file(path, max_bytes, what);
  if (!f.problem.empty()) throw std::runtime_error(path + ": " + f.problem);
  std::vector<CsvLine> lines;
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first cell.
  const std::string bom = "\xEF\xBB\xBF";
  std::istringstream in(f.text.compare(0, bom.size(), bom) == 0 ? f.text.substr(bom.size()) : f.text);
  std::string line;
  const auto trimmed = [](const std::string& c) {  // blanks around a cell ("0, 0") are not part of it
    const auto b = c.find_first_not_of(" \t"), e = c.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : c.substr(b, e - b + 1);
  };
  for (int no = 1; std::getline(in, line); ++no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
    if (const std::string content = trimmed(line); content.empty() || content[0] == '#') continue;
    CsvLine l{no, line, {}};
    // Every comma separates two cells, so "x_m,y_m," has an empty third cell, as "x_m,,y_m" has an empty
    // second one (std::getline would drop a last empty cell and accept the first).
    for (std::size_t begin = 0;;) {
      const std::size_t comma = line.find(',', begin);
      l.cells.push_back(trimmed(line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin)));
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
    lines.push_back(std::move(l));
  }
  return lines;
}

}  // namespace towsim::io
