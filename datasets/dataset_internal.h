// Backends of datasets/dataset.h: one writer/reader per format. Not part of the public API.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "reports/tum_io.h"

namespace datasets::internal {

// A dataset without usable extrinsics: take the preset's (options) or Table 1's, say which in
// the report and warn, naming what was missing (e.g. "no calib.yaml extrinsics").
void UseFallbackExtrinsics(const ReadOptions& options,
                           const std::string& missing,
                           DatasetMetadata* metadata,
                           ReadReport* report);

class FormatWriter {
 public:
  virtual ~FormatWriter() = default;
  virtual void Write(const feed::SensorMessage& message) = 0;
  virtual void WriteTruth(const fusion::StampedPose& pose) = 0;
  virtual void Close() = 0;
};

std::unique_ptr<FormatWriter> OpenBagWriter(const std::string& path,
                                            const DatasetMetadata& metadata,
                                            const WriteOptions& options);
std::unique_ptr<FormatWriter> OpenMcapWriter(const std::string& path,
                                             const DatasetMetadata& metadata,
                                             const WriteOptions& options);
std::unique_ptr<FormatWriter> OpenKittiWriter(const std::string& path,
                                              const DatasetMetadata& metadata);

// Throws glio::InputError naming the file and the byte where a bag breaks the version 2.0 format
// in a way rosbag_storage would not survive (datasets/dataset_bag_check.cc): lengths past their
// file or chunk, header fields past their header, index entries off the chunk's records, a chunk
// that does not decompress to its size. ReadBag calls it before rosbag opens the file.
void CheckBagStructure(const std::string& path);

ReadReport ReadBag(const std::string& path,
                   const ReadOptions& options,
                   const MessageSink& sink,
                   DatasetMetadata* metadata,
                   reports::Trajectory* truth);
ReadReport ReadMcap(const std::string& path,
                    const ReadOptions& options,
                    const MessageSink& sink,
                    DatasetMetadata* metadata,
                    reports::Trajectory* truth);
// True when the file starts with the MCAP magic bytes.
bool HasMcapMagic(const std::string& path);
ReadReport ReadKitti(const std::string& path,
                     const ReadOptions& options,
                     const MessageSink& sink,
                     DatasetMetadata* metadata,
                     reports::Trajectory* truth);

// The first line of a library's exception text, without a trailing source location: rosbag and
// roscpp messages span lines and name the library's own source file.
std::string FirstLine(const std::string& text);

// Whole nanoseconds of a stamp, split as ros::Time splits it (seconds floor, rounded rest).
std::int64_t StampToNs(double t_s);

// Topic of the bag's exact stamps (std_msgs/Float64MultiArray, one message per stream written
// at close: layout.dim[0].label = the stream's topic, data = its stamps in write order).
inline constexpr const char* kExactStampsTopic = "/glio/exact_stamps";

// The metadata as YAML (lidar model, rate, layout, frames, exact 3x4 extrinsics): the bag's
// /glio/metadata string and the KITTI folder's calib.yaml.
std::string MetadataToYaml(const DatasetMetadata& metadata);
// Parses MetadataToYaml's text; `where` names the file for error messages. Returns false when
// the text carries no extrinsics.
bool MetadataFromYaml(const std::string& text, const std::string& where, DatasetMetadata* metadata);

// Throws glio::InputError naming `where` and the transform when an extrinsic is not a finite rigid
// transform.
void CheckExtrinsics(const fusion::Extrinsics& extrinsics, const std::string& where);

// Drops NaN/inf points, points whose time is far outside the sweep, fills missing per-point times
// and rings, and shifts the stamp so that every offset is >= 0. Returns false when the sweep is
// left empty.
bool SanitizeCloud(fusion::PointCloud* cloud, bool has_time, double period_s, ReadReport* report);

// Adds the per-kind warning lines from the counters.
void SummarizeWarnings(ReadReport* report);

// The report's closing fields: the point-time convention when the reader found none, the
// per-kind warnings; throws glio::InputError(no_scans_error) when no scan was usable.
void FinishReport(const std::string& no_scans_error, ReadReport* report);

// The phases every reader runs in this order (ReadKitti, and ReadRosRecording for bags and MCAP
// files), `format` supplying its own steps:
//   1. format.Open(report): what the recording holds (topics, files);
//   2. format.ReadMetadata(metadata, report): lidar model, rate, frames and the extrinsics, false
//      when it carries none; then the fallback extrinsics (UseFallbackExtrinsics, the reason from
//      format.MissingExtrinsics(report));
//   3. the sweep period: the metadata's LiDAR rate, else options.default_scan_period_s;
//   4. format.Stream(metadata, period_s, sink, truth, report): every message to the sink in
//      feeding order, the truth into `truth` when not null, the repairs counted;
//   5. FinishReport with format.NoScansError(report).
template <class Format>
ReadReport ReadInPhases(Format& format,
                        DatasetFormat kind,
                        const ReadOptions& options,
                        const MessageSink& sink,
                        DatasetMetadata* metadata,
                        reports::Trajectory* truth) {
  ReadReport report;
  report.format = kind;
  format.Open(&report);
  if (!format.ReadMetadata(metadata, &report)) {
    UseFallbackExtrinsics(options, format.MissingExtrinsics(report), metadata, &report);
  }
  const double period_s =
      metadata->lidar_rate_hz > 0.0 ? 1.0 / metadata->lidar_rate_hz : options.default_scan_period_s;
  format.Stream(*metadata, period_s, sink, truth, &report);
  FinishReport(format.NoScansError(report), &report);
  return report;
}

}  // namespace datasets::internal
