#include "missionlog/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>

#include "common/errors.h"
#include "common/input_files.h"
#include "common/time_format.h"

namespace cleanmap::missionlog {
namespace {

std::string Trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

// Splits one line; returns false on an unterminated quote.
bool SplitLine(std::string_view line, std::vector<std::string>* fields) {
  fields->clear();
  std::string field;
  bool quoted = false, was_quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        field += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && Trim(field).empty()) {
      quoted = was_quoted = true;
      field.clear();
    } else if (c == ',') {
      fields->push_back(was_quoted ? field : Trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) return false;
  fields->push_back(was_quoted ? field : Trim(field));
  return true;
}

}  // namespace

CsvTable CsvTable::Read(std::istream& in, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  std::string line;
  int line_number = 0;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (!SplitLine(line, &fields)) {
      throw InvalidInput(source + ":" + std::to_string(line_number) + ": unterminated quote");
    }
    if (table.header_.empty()) {
      table.header_ = fields;
      continue;
    }
    if (fields.size() != table.header_.size()) {
      throw InvalidInput(source + ":" + std::to_string(line_number) + ": expected " +
                         std::to_string(table.header_.size()) + " fields as in the header, got " +
                         std::to_string(fields.size()));
    }
    table.rows_.push_back({line_number, fields});
  }
  if (in.bad()) throw InvalidInput(source + ": read error");
  if (table.header_.empty()) throw InvalidInput(source + ": empty file (no header row)");
  return table;
}

CsvTable CsvTable::ReadFile(const std::string& path) {
  RequireInputFile(path, kMaxTableFileBytes);
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open file");
  return Read(in, path);
}

std::optional<size_t> CsvTable::FindColumn(std::string_view name) const {
  for (size_t k = 0; k < header_.size(); ++k) {
    if (header_[k] == name) return k;
  }
  return std::nullopt;
}

size_t CsvTable::Column(std::string_view name) const {
  if (const auto k = FindColumn(name)) return *k;
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ",") + h;
  throw InvalidInput(source_ + ":1: missing column '" + std::string(name) + "' (header is '" +
                     have + "')");
}

void CsvTable::Fail(size_t row, size_t column, const std::string& what) const {
  throw InvalidInput(source_ + ":" + std::to_string(rows_[row].line) + ": column " +
                     header_[column] + ": " + what);
}

double CsvTable::Number(size_t row, size_t column) const {
  const std::string& text = Field(row, column);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    Fail(row, column, "'" + text + "' is not a number");
  }
  if (!std::isfinite(value)) Fail(row, column, "'" + text + "' is not finite");
  return value;
}

double CsvTable::Instant(size_t row, size_t column) const {
  const std::string& text = Field(row, column);
  const auto t = ParseInstant(text);
  if (!t) Fail(row, column, "'" + text + "' is neither an RFC 3339 time nor Unix seconds");
  return *t;
}

int CsvTable::Count(size_t row, size_t column) const {
  const std::string& text = Field(row, column);
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || value < 0) {
    Fail(row, column, "'" + text + "' is not a whole number");
  }
  return value;
}

bool CsvTable::Flag(size_t row, size_t column) const {
  const std::string& text = Field(row, column);
  if (text == "1" || text == "true" || text == "yes") return true;
  if (text == "0" || text == "false" || text == "no") return false;
  Fail(row, column, "'" + text + "' is not 0/1/true/false");
}

}  // namespace cleanmap::missionlog
