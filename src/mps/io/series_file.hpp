#pragma once
/// Time series files of wave-maker motions: CSV, lines starting with '#' are comments, a header line names
/// the columns, then one row of numbers per time, the first column the time t [s], increasing.
#include <filesystem>
#include <string>
#include <vector>

#include "mps/core/types.hpp"

namespace mps::io {

/// One column of a series file against its time column.
struct Series {
  std::vector<Real> times;   ///< [s]
  std::vector<Real> values;  ///< in the file's unit
  std::string column;        ///< the column's name in the header
};

/// The cells of one CSV line (no quoting), each without its leading and trailing blanks.
std::vector<std::string> split_csv_line(const std::string& line);

/// Reads `column` (the second column when empty) of a series file. Returns the reason it cannot, naming the
/// file and the line, in `error` (and an empty series).
Series read_series(const std::filesystem::path& file, const std::string& column, std::string& error);

}  // namespace mps::io
