// The CSV files that users name (waypoint lists, the sea-trials inputs and measurements): read whole from a
// regular file of bounded size (a FIFO or /dev/zero would never end, a directory reads as empty), split at
// commas, CRLF line ends and a UTF-8 byte order mark tolerated, blanks around each cell dropped, blank lines
// and '#' comment lines skipped. What the cells mean is the
// caller's; every error names the file (and the line, where there is one).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace towsim::io {

struct CsvLine {
  int number = 0;                  ///< 1-based line number in the file
  std::string text;                ///< the line as read (without its line end)
  std::vector<std::string> cells;  ///< split at commas, each without the blanks around it
};

/// The file's lines with content. `what` names the kind of file in errors ("waypoint file": "cannot open the
/// waypoint file", "waypoint files are limited to ..."); a file larger than max_bytes is refused with both
/// sizes.
std::vector<CsvLine> read_csv_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

}  // namespace towsim::io
