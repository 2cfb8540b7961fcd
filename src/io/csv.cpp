#include "reachcast/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"

namespace reachcast {

namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

/// Parses the whole field as a number; false if it is not one (or has trailing
/// characters).
bool parse_number(std::string_view field, double* value) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), *value);
  return ec == std::errc() && end == field.data() + field.size();
}

std::vector<std::string_view> split(std::string_view line, char delimiter) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(delimiter, start);
    fields.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

}  // namespace

void CsvReadOptions::validate() const {
  check_option(delimiter != '\n' && delimiter != '\r' && delimiter != '.' && delimiter != '-',
               "CsvReadOptions::delimiter = '", delimiter,
               "': must not be a line break or a character of a number");
  check_option(expected_columns >= 0, "CsvReadOptions::expected_columns = ", expected_columns,
               ": must be ≥ 0 (0 accepts any count)");
}

int CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return int(i);
  }
  return -1;
}

std::string CsvTable::where(Index row) const {
  return detail::concat(source, ":", lines.at(std::size_t(row)));
}

CsvTable parse_csv(std::string_view text,
                   const std::string& source,
                   const CsvReadOptions& options) {
  options.validate();
  CsvTable table;
  table.source = source;
  std::vector<double> values;  // row-major while reading
  Index columns = options.expected_columns;
  int columns_line = 0;  // line that fixed the column count (0: the options did)
  int line_number = 0;
  std::size_t position = 0;
  while (position <= text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    check_input(line.size() <= kMaxLineBytes, source, ":", line_number,
                ": line longer than the limit of ", kMaxLineBytes, " bytes");
    if (trim(line).empty()) continue;

    const auto fields = split(line, options.delimiter);
    double first = 0;
    if (table.lines.empty() && table.header.empty() && options.allow_header &&
        !parse_number(fields[0], &first)) {
      for (const auto& f : fields) table.header.emplace_back(excerpt(f));
      check_input(columns == 0 || Index(fields.size()) == columns, source, ":", line_number,
                  ": the header has ", fields.size(), " columns, expected ", columns);
      columns = Index(fields.size());
      columns_line = line_number;
      continue;
    }
    if (columns == 0) {
      columns = Index(fields.size());
      columns_line = line_number;
    }
    if (Index(fields.size()) != columns) {
      // A last row without its newline and with too few fields: the file was
      // cut off.
      check_input(position <= text.size() || Index(fields.size()) > columns, source, ":",
                  line_number, ": truncated last line: found ", fields.size(), " fields, expected ",
                  columns, " (the file ends in the middle of a row)");
      throw InputError(detail::concat(
          source, ":", line_number, ": found ", fields.size(), " fields, expected ", columns,
          columns_line > 0 ? detail::concat(" (as on line ", columns_line, ")") : std::string()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double value = 0;
      const bool number = parse_number(fields[i], &value);
      if (!number || !std::isfinite(value)) {
        const std::string name =
            i < table.header.size() ? detail::concat(" (", table.header[i], ")") : std::string();
        throw InputError(detail::concat(source, ":", line_number, ":", i + 1, ": expected a ",
                                        number ? "finite " : "", "number", name, ", found ",
                                        fields[i].empty()
                                            ? std::string("an empty field")
                                            : detail::concat("'", excerpt(fields[i]), "'")));
      }
      values.push_back(value);
    }
    table.lines.push_back(line_number);
  }
  check_input(!table.lines.empty(), source,
              ": no data rows (expected lines of numbers separated by '", options.delimiter, "')");
  const Index rows = Index(table.lines.size());
  table.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), rows, columns);
  return table;
}

CsvTable read_csv(const std::string& path, const CsvReadOptions& options) {
  return parse_csv(read_text_file(path), path, options);
}

std::string read_text_file(const std::string& path) {
  return read_input_file(path, "CSV", {kMaxRecordingBytes, kMaxLineBytes});
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[128];
  // Fixed notation is easy to read and diff; beyond 1e15 it would need more
  // digits than exist.
  if (std::abs(value) < 1e15) {
    const auto fixed =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 9);
    double back = 0;
    if (fixed.ec == std::errc() && std::from_chars(buffer, fixed.ptr, back).ec == std::errc() &&
        back == value) {
      return std::string(buffer, fixed.ptr);
    }
  }
  const auto shortest = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, shortest.ptr);
}

void append_csv_row(const Eigen::Ref<const Vector>& values, std::string* out) {
  for (Index i = 0; i < values.size(); ++i) {
    if (i > 0) out->push_back(',');
    out->append(format_number(values[i]));
  }
  out->push_back('\n');
}

}  // namespace reachcast
