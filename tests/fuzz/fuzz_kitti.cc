// libFuzzer target: the KITTI-style folder reader. Input: '\0'-separated parts written as
// times.txt, imu.csv, gnss.csv, calib.yaml, feed_order.csv, ground_truth.tum,
// velodyne/000000.bin, velodyne_times/000000.bin, velodyne/000001.bin. Properties: bad input is a
// glio::InputError; what reads is finite and in time order per sensor.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kFiles[] = {"times.txt",
                                       "imu.csv",
                                       "gnss.csv",
                                       "calib.yaml",
                                       "feed_order.csv",
                                       "ground_truth.tum",
                                       "velodyne/000000.bin",
                                       "velodyne_times/000000.bin",
                                       "velodyne/000001.bin"};
  if (size > 256 * 1024) return 0;
  const std::filesystem::path dir = glio_fuzz::Scratch("kitti");
  std::filesystem::create_directories(dir / "velodyne");
  std::filesystem::create_directories(dir / "velodyne_times");
  const std::vector<std::string> parts = glio_fuzz::Split(data, size, std::size(kFiles));
  for (std::size_t i = 0; i < parts.size(); ++i) glio_fuzz::Write(dir / kFiles[i], parts[i]);
  datasets::SensorLog log;
  try {
    log = datasets::ReadSensorLog(dir.string(), {});
  } catch (const glio::InputError&) {
    return 0;
  }
  double last_imu = -INFINITY;
  for (const feed::SensorMessage& m : log.messages) {
    if (const auto* s = std::get_if<fusion::ImuSample>(&m)) {
      GLIO_FUZZ_CHECK(s->accel_mps2.allFinite() && s->gyro_radps.allFinite());
      GLIO_FUZZ_CHECK(s->t_s > last_imu);
      last_imu = s->t_s;
    } else if (const auto* c = std::get_if<fusion::PointCloud>(&m)) {
      GLIO_FUZZ_CHECK(std::isfinite(c->t_start_s));
      GLIO_FUZZ_CHECK(c->time_offset_s.size() == c->size());
      for (const Eigen::Vector3f& p : c->points_lidar) GLIO_FUZZ_CHECK(p.allFinite());
    } else if (const auto* f = std::get_if<fusion::GnssFix>(&m)) {
      GLIO_FUZZ_CHECK(std::isfinite(f->t_s));
    }
  }
  return 0;
}
