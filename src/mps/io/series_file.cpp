#include "mps/io/series_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

namespace mps::io {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = line.find(',', at);
    std::string cell = line.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const auto first = cell.find_first_not_of(" \t\r"), last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
    if (comma == std::string::npos) return cells;
    at = comma + 1;
  }
}

namespace {

bool parse_number(const std::string& text, Real& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

}  // namespace

Series read_series(const std::filesystem::path& file, const std::string& column, std::string& error) {
  Series s;
  std::ifstream in(file);
  if (!in) {
    error = fmt::format("{}: cannot be read (missing or not readable)", file.string());
    return {};
  }
  std::string line;
  int number = 0;
  std::ptrdiff_t index = -1;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto cells = split_csv_line(line);
    if (index < 0) {  // the header
      width = cells.size();
      if (width < 2) {
        error = fmt::format("{}, line {}: the header names {} column(s); a series needs t and a value",
                            file.string(), number, width);
        return {};
      }
      for (std::size_t k = 1; k < width && index < 0; ++k)
        if (column.empty() || cells[k] == column) index = static_cast<std::ptrdiff_t>(k);
      if (index < 0) {
        error =
            fmt::format("{}, line {}: no column named \"{}\" in the header", file.string(), number, column);
        return {};
      }
      s.column = cells[index];
      continue;
    }
    Real t = 0, v = 0;
    if (cells.size() != width || !parse_number(cells[0], t) || !parse_number(cells[index], v)) {
      error = fmt::format("{}, line {}: not {} numbers: \"{}\"", file.string(), number, width, line);
      return {};
    }
    if (!s.times.empty() && !(t > s.times.back())) {
      error = fmt::format("{}, line {}: t = {:g} s does not increase (the line before has {:g} s)",
                          file.string(), number, t, s.times.back());
      return {};
    }
    s.times.push_back(t);
    s.values.push_back(v);
  }
  if (index < 0) {
    error = fmt::format("{}: holds no header line", file.string());
    return {};
  }
  if (s.times.size() < 2) {
    error = fmt::format("{}: holds {} row(s) of numbers; a series needs at least two", file.string(),
                        s.times.size());
    return {};
  }
  return s;
}

}  // namespace mps::io
