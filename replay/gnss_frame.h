// The estimate of a GLIO core that uses GNSS in the GNSS frame, through its own alignment: where
// the robot would have said it was on the Earth at each scan, with no anchor on the truth and no
// alignment to it (report.json: ate_gnss_frame).
#pragma once

#include <optional>
#include <vector>

#include "fusion/odometry.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace replay {

// Each scan pose T_W_body mapped into G by the T_W_G the core held after that scan
// (ScanRecord::T_world_enu), then into the truth's frame: G's plane coordinates about the core's
// GNSS origin to geodetic (fusion::GaussKruger) to the truth's frame (ENU about its geodetic
// origin, GeographicLib::LocalCartesian, as the simulator's receiver about the orchard's). The
// orchard frame and G are both east-north-up; their axes differ by the meridian convergence and the
// tangent planes' tilt, under 2e-5 rad across an orchard of a few hundred metres, and the
// orientation is taken over unturned. Poses before the core knew T_W_G's yaw take the first T_W_G
// that had it (the few metres of the yaw baseline). Empty when the core never had one.
reports::Trajectory EstimateInGnssFrame(const std::vector<fusion::StampedPose>& poses,
                                        const std::vector<fusion::ScanRecord>& records,
                                        const fusion::Geodetic& gnss_origin,
                                        const fusion::Geodetic& truth_origin);

// The ATE of that estimate against the truth (report.json: ate_gnss_frame), the loop's and the
// replay's: the poses matched by time, no anchor, no alignment; none under three matches.
std::optional<reports::AteBlock> GnssFrameAte(const reports::Trajectory& truth,
                                              const reports::Trajectory& estimate_gnss_frame);

}  // namespace replay
