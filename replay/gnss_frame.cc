#include "replay/gnss_frame.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>

#include "fusion/gnss.h"
#include "metrics/metrics.h"

namespace replay {

reports::Trajectory EstimateInGnssFrame(const std::vector<fusion::StampedPose>& poses,
                                        const std::vector<fusion::ScanRecord>& records,
                                        const fusion::Geodetic& gnss_origin,
                                        const fusion::Geodetic& truth_origin) {
  reports::Trajectory out;
  const auto known = std::find_if(records.begin(), records.end(),
                                  [](const fusion::ScanRecord& r) { return r.gnss_yaw_known; });
  if (known == records.end()) return out;
  const fusion::GaussKruger plane(gnss_origin.lat_deg, gnss_origin.lon_deg, gnss_origin.alt_m);
  const GeographicLib::LocalCartesian orchard(truth_origin.lat_deg, truth_origin.lon_deg,
                                              truth_origin.alt_m);
  out.Reserve(poses.size());
  auto record = records.begin();
  for (const fusion::StampedPose& p : poses) {
    // The last scan at or before the pose (records and poses are both in time order).
    while (std::next(record) != records.end() && std::next(record)->t_end_s <= p.t_s) ++record;
    const Eigen::Isometry3d& T_world_enu =
        record < known ? known->T_world_enu : record->T_world_enu;
    const Eigen::Isometry3d T_enu_body = T_world_enu.inverse() * p.T_world_body;
    double lat = 0.0, lon = 0.0, alt = 0.0;
    plane.Reverse(T_enu_body.translation(), &lat, &lon, &alt);
    Eigen::Vector3d p_orchard;
    orchard.Forward(lat, lon, alt, p_orchard.x(), p_orchard.y(), p_orchard.z());
    out.Push(p.t_s, p_orchard, Eigen::Quaterniond(T_enu_body.linear()));
  }
  return out;
}

std::optional<reports::AteBlock> GnssFrameAte(const reports::Trajectory& truth,
                                              const reports::Trajectory& estimate_gnss_frame) {
  const metrics::Association a =
      metrics::Associate(truth, estimate_gnss_frame, metrics::kDefaultMaxTimeDiff_s);
  if (a.size() < 3) return std::nullopt;
  return metrics::ComputeAte(truth.Select(a.gt_index), estimate_gnss_frame.Select(a.est_index));
}

}  // namespace replay
