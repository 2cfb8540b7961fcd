#pragma once
/// Numeric CSV tables and the text of numbers: the shared layer under every CSV
/// format of reachcast.

#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// How to read a numeric CSV file.
struct CsvReadOptions {
  char delimiter = ',';
  /// Number of fields every row must have; 0 accepts any count that is the same
  /// on every row.
  int expected_columns = 0;
  /// Read a first line whose first field is not a number as the column names.
  bool allow_header = true;

  /// @throws OptionError naming the field, its value and the
  /// constraint.
  void validate() const;
};

/// The numbers of a CSV file. Blank lines are skipped; spaces, tabs and '\r'
/// around fields are ignored, so files written on Windows read the same.
struct CsvTable {
  std::string source;               ///< where the text came from (a path), for messages
  std::vector<std::string> header;  ///< column names if the file has a header line, else empty
  Matrix values;                    ///< rows × columns, every value finite
  std::vector<int> lines;           ///< 1-based line number of each row of `values`

  Index num_rows() const { return values.rows(); }
  Index num_columns() const { return values.cols(); }
  /// Index of a header column, or −1.
  int column(std::string_view name) const;
  /// "source:line" of a row, for messages about its content.
  std::string where(Index row) const;
};

/// Reads a numeric CSV file.
/// @throws InputError with one line "path:line:field: found …, expected …" on
/// the first bad cell (an excerpt of it), a row of the wrong length, a line
/// longer than kMaxLineBytes, or a file with no rows.
CsvTable read_csv(const std::string& path, const CsvReadOptions& options = {});

/// Parses CSV text; `source` names it in messages. Same rules as read_csv.
CsvTable parse_csv(std::string_view text,
                   const std::string& source,
                   const CsvReadOptions& options = {});

/// Text of a number that reads back to exactly the same double: fixed notation
/// with 9 decimals when that is exact, otherwise the shortest exact
/// representation. NaN and infinities are written as "nan", "inf" and "-inf".
std::string format_number(double value);

/// Appends `values` to `out` as one CSV line (format_number, ',' between, '\n'
/// at the end).
void append_csv_row(const Eigen::Ref<const Vector>& values, std::string* out);

/// Reads a whole CSV text file within the limits of core/input.hpp (file size,
/// line length). @throws InputError naming the path if it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace reachcast
