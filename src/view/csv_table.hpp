#pragma once
// A checked reader for the CSVs biped writes (run.csv, <controller>.csv,
// steps.csv, samples.csv, history.csv, pareto.csv), for `biped view`: the
// page is drawn from these numbers, so a truncated or edited file is refused
// with FILE:LINE and the column (ViewError, exit 2), never drawn half-read.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace biped::view {

struct CsvSpec {
  std::vector<std::string> required;  // columns that must be in the header
  std::vector<std::string> text;      // columns kept as text (the others must be numbers)
  std::vector<std::string> finite;    // numeric columns that must be finite in every row
  bool time_column = false;           // column 't' never goes back
  std::size_t max_rows = 0;           // rows kept (the others are counted); 0: all
};

// Column-major: numbers of the numeric columns (an empty cell, nan, inf as
// NaN/inf), texts of the text columns.
struct CsvTable {
  std::filesystem::path path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> num;        // per column (empty for a text column)
  std::vector<std::vector<std::string>> text;  // per column (empty for a numeric column)
  std::size_t rows = 0;                        // rows kept
  std::size_t rows_total = 0;                  // rows in the file
  int index(const std::string& name) const;    // -1 when absent
  bool has(const std::string& name) const { return index(name) >= 0; }
  const std::vector<double>& col(const std::string& name) const;            // throws ViewError when absent
  const std::vector<std::string>& text_col(const std::string& name) const;  // throws ViewError when absent
};

// Reads and checks path: a header, every row with the header's number of fields,
// every numeric cell a number, the last line ended by its newline (a file cut
// mid-row is refused). Fields may be quoted as RFC 4180 ("a,b", "say ""x""").
// Throws ViewError naming the file (and LINE and column).
CsvTable read_csv_table(const std::filesystem::path& path, const CsvSpec& spec);

// One CSV line split into its fields (quotes removed); false when a quote is left open.
bool split_csv_fields(const std::string& line, std::vector<std::string>& out);

}  // namespace biped::view
