// libFuzzer target: the run folder's CSV readers (errors.csv, gnss_fixes.csv; glio render and
// glio compare read them back). Properties: bad input is a glio::InputError naming the file;
// what reads writes and reads back to as many rows.
#include <cstdint>
#include <string>

#include "reports/csv_io.h"
#include "reports/tum_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = glio_fuzz::Scratch("csv");
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = (dir / "in.csv").string();
  glio_fuzz::Write(path, text);
  try {
    const std::vector<reports::ErrorRow> rows = reports::ReadErrorsCsv(path);
    reports::WriteErrorsCsv(path, rows);
    GLIO_FUZZ_CHECK(reports::ReadErrorsCsv(path).size() == rows.size());
  } catch (const glio::InputError& e) {
    GLIO_FUZZ_CHECK(std::string(e.what()).find("in.csv") != std::string::npos);
  }
  glio_fuzz::Write(path, text);
  try {
    const std::vector<reports::GnssPoint> points = reports::ReadGnssCsv(path);
    reports::WriteGnssCsv(path, points);
    GLIO_FUZZ_CHECK(reports::ReadGnssCsv(path).size() == points.size());
  } catch (const glio::InputError& e) {
    GLIO_FUZZ_CHECK(std::string(e.what()).find("in.csv") != std::string::npos);
  }
  return 0;
}
