// The body of the dataset-file fuzz targets (fuzz_bag.cc, fuzz_mcap.cc): the input is written to
// a file and read as a dataset. Properties: bad input is a glio::InputError (never another
// exception, a crash or a hang); what reads is finite.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "datasets/dataset.h"
#include "tests/fuzz/fuzz_common.h"

namespace glio_fuzz {

inline int FuzzDatasetFile(const std::filesystem::path& dir,
                           const char* file_name,
                           const std::uint8_t* data,
                           std::size_t size) {
  if (size > 1024 * 1024) return 0;
  const std::string path = (dir / file_name).string();
  Write(path, std::string(reinterpret_cast<const char*>(data), size));
  datasets::SensorLog log;
  try {
    log = datasets::ReadSensorLog(path, {});
  } catch (const glio::InputError&) {
    return 0;
  }
  for (const feed::SensorMessage& m : log.messages) {
    if (const auto* s = std::get_if<fusion::ImuSample>(&m)) {
      GLIO_FUZZ_CHECK(s->accel_mps2.allFinite() && std::isfinite(s->t_s));
    } else if (const auto* c = std::get_if<fusion::PointCloud>(&m)) {
      for (const Eigen::Vector3f& p : c->points_lidar) GLIO_FUZZ_CHECK(p.allFinite());
    }
  }
  return 0;
}

}  // namespace glio_fuzz
