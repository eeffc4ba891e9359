// CSV imports: trajectory and table files (missionlog/csv_table.h) and labelled 2D laser scans
// (perception/laser/scan_csv.h). Bad files must throw InvalidInput with a line number, never
// crash.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "common/errors.h"
#include "missionlog/csv_table.h"
#include "perception/laser/scan_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(text);
    const missionlog::CsvTable table = missionlog::CsvTable::Read(in, "fuzz.csv");
    for (size_t r = 0; r < table.row_count(); ++r) (void)table.Line(r);
  } catch (const InvalidInput&) {
  }
  for (bool labelled : {false, true}) {
    try {
      std::istringstream in(text);
      (void)perception::ReadScanCsv(in, labelled);
    } catch (const InvalidInput&) {
    }
  }
  return 0;
}
