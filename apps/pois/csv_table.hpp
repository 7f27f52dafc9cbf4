// A CSV file with a header row, read into named numeric columns (empty cells: NaN).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pois::app {

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  // Throws InputError naming the file when it cannot be read, is not a regular file (a FIFO,
  // a device) or has ragged rows.
  static CsvTable read(const std::filesystem::path& path);
  // Index of `name`; throws InputError naming `origin` when it is missing.
  std::size_t column(const std::string& name, const std::string& origin) const;
  std::vector<double> values(const std::string& name, const std::string& origin) const;
};

}  // namespace pois::app
