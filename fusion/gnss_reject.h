// Why the GNSS checks of the fusion core (fusion/gnss.h, fusion/gnss_filter.h) did not use a
// fix; apart from gnss.h so the public odometry header needs no GeographicLib.
#pragma once

namespace fusion {

// Why a fix was not used.
enum class GnssReject {
  kNone = 0,
  kNoFix,
  kFewSatellites,
  kHealthDistance,
  kNotAligned,
  kStale,
  kInnovation,    // gnss_filter.h: innovation chi^2 against the prediction
  kDisplacement,  // gnss_filter.h: displacement chi^2 against the odometry's
};
const char* ToString(GnssReject r);

}  // namespace fusion
