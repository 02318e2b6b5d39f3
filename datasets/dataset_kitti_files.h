// The files of a KITTI-style folder as the reader sees them (dataset_kitti.cc lists them): scan
// file names, rows of the text files, numbers, counts and stamps checked with file:line errors,
// and one scan with its per-point times. Not part of the public API.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fusion/types.h"

namespace datasets::internal {

// velodyne/NNNNNN.bin and velodyne_times/NNNNNN.bin of scan `index`.
std::string ScanName(std::size_t index);

// Lines of a text file: blank lines and '#' comments skipped, a header row only as the first
// line of a CSV or TUM file (times.txt and poses.txt have none, so every other line is data and a
// malformed one is an error, never silently skipped); calls fn(line_number, cells). Missing
// optional files give no lines; anything but a regular file is an error (a FIFO would block).
void ForEachRow(const std::filesystem::path& file,
                char separator,
                const std::function<void(int line, const std::vector<std::string>& cells)>& fn);

// A finite number in `cell`, else glio::InputError "file:line: column ...".
double Number(const std::filesystem::path& file,
              int line,
              const std::string& cell,
              const char* column);
// A message count: a whole number in [0, 2^53) (a negative or fractional count, cast to size_t,
// was undefined behaviour; found by tests/fuzz/fuzz_kitti).
std::size_t Count(const std::filesystem::path& file,
                  int line,
                  const std::string& cell,
                  const char* column);
// A decimal stamp in seconds ("12.5", "1339759140.123456789", "5e-05").
double Stamp(const std::filesystem::path& file, int line, const std::string& cell);

// Scan `index` stamped stamp_s: velodyne/ points and, when present, velodyne_times/ per-point
// times and rings (`has_time`).
fusion::PointCloud LoadScan(const std::filesystem::path& root,
                            std::size_t index,
                            double stamp_s,
                            bool* has_time);

}  // namespace datasets::internal
