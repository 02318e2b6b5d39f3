// libFuzzer target: the TUM trajectory reader (glio eval, --gt, run folders). Properties: bad
// input is a glio::InputError; a trajectory that reads has finite, bounded poses and unit
// quaternions, and writes and reads back to as many poses.
#include <cmath>
#include <cstdint>
#include <string>

#include "reports/tum_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  reports::Trajectory t;
  try {
    t = reports::ParseTum(text, "fuzz.tum");
  } catch (const glio::InputError&) {
    return 0;
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    GLIO_FUZZ_CHECK(std::isfinite(t.t_s[i]));
    GLIO_FUZZ_CHECK(t.position_m[i].allFinite());
    GLIO_FUZZ_CHECK(t.position_m[i].cwiseAbs().maxCoeff() <= reports::kMaxTumCoordinate_m);
    GLIO_FUZZ_CHECK(std::abs(t.rotation[i].norm() - 1.0) < 1e-9);
  }
  const reports::Trajectory back = reports::ParseTum(reports::FormatTum(t), "back.tum");
  GLIO_FUZZ_CHECK(back.size() == t.size());
  return 0;
}
