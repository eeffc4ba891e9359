// A small CSV reader for import files: a header row naming the columns, then data rows.
// Blank lines and lines starting with '#' are skipped; fields may be double-quoted (RFC 4180).
// Every error names the file and line.
#pragma once

#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cleanmap::missionlog {

class CsvTable {
 public:
  // Reads all of `in`; `source` names it in error messages. Throws InvalidInput.
  static CsvTable Read(std::istream& in, const std::string& source);
  static CsvTable ReadFile(const std::string& path);

  // Index of a column by header name; throws InvalidInput naming the missing column.
  size_t Column(std::string_view name) const;
  std::optional<size_t> FindColumn(std::string_view name) const;

  size_t row_count() const { return rows_.size(); }
  const std::string& Field(size_t row, size_t column) const { return rows_[row].fields[column]; }
  int Line(size_t row) const { return rows_[row].line; }
  const std::string& source() const { return source_; }

  // Typed access; errors read "FILE:LINE: column NAME: ...".
  double Number(size_t row, size_t column) const;
  double Instant(size_t row, size_t column) const;  // RFC 3339 or Unix seconds
  bool Flag(size_t row, size_t column) const;       // 0/1/true/false/yes/no
  int Count(size_t row, size_t column) const;       // a whole number, 0..2^31-1
  [[noreturn]] void Fail(size_t row, size_t column, const std::string& what) const;

 private:
  struct Row {
    int line;
    std::vector<std::string> fields;
  };
  std::string source_;
  std::vector<std::string> header_;
  std::vector<Row> rows_;
};

}  // namespace cleanmap::missionlog
