// Tests the writers and readers of reports/ against hostile conditions: coordinates that would
// overflow every metric are rejected at the TUM line, a full disk (file-size limit) leaves no
// temporary file behind, and a rerun into a folder leaves no estimate of the previous run.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <string>

#include "reports/run_folder.h"
#include "reports/tum_io.h"

namespace reports {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::path(GLIO_BINARY_DIR) / "test_scratch" / ("hostile_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(HostileIo, HugeTumCoordinatesAreRejectedNamingTheLine) {
  EXPECT_NO_THROW(ParseTum("0 6378137 0 0 0 0 0 1\n", "ecef.tum"));
  for (const char* line : {"0 1e308 0 0 0 0 0 1", "0 0 0 -1e10 0 0 0 1", "1e300 0 0 0 0 0 0 1"}) {
    try {
      ParseTum(std::string("0 0 0 0 0 0 0 1\n") + line + "\n", "big.tum");
      ADD_FAILURE() << line << ": accepted";
    } catch (const glio::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("big.tum:2: column", 0), 0u) << e.what();
    }
  }
}

// A quaternion of huge components is a rotation like any other: its norm overflowed to inf and
// the pose read with a zero quaternion (found by tests/fuzz/fuzz_tum).
TEST(HostileIo, HugeQuaternionReadsAsAUnitRotation) {
  const Trajectory t = ParseTum("1 5 2 0 8.99e297 50 0 0\n", "huge_q.tum");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t.rotation[0].norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.rotation[0].x(), 1.0, 1e-12);
}

TEST(HostileIo, FailedAtomicWriteLeavesNoTemporaryFile) {
  const fs::path dir = Scratch("full_disk");
  const fs::path path = dir / "report.json";
  // A file-size limit makes writes fail like a full disk (EFBIG instead of ENOSPC).
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGXFSZ, &ignore, &old);
  rlimit saved{};
  getrlimit(RLIMIT_FSIZE, &saved);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    WriteFileAtomic(path.string(), std::string(1 << 20, 'x'));
  } catch (const std::runtime_error& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("report.json: write failed"), std::string::npos)
        << e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  sigaction(SIGXFSZ, &old, nullptr);
  EXPECT_TRUE(threw);
  for (const auto& entry : fs::directory_iterator(dir)) {
    ADD_FAILURE() << "left behind: " << entry.path();
  }
}

Trajectory Line(double y) {
  Trajectory t;
  for (int i = 0; i < 5; ++i) t.Push(i, Eigen::Vector3d(i, y, 0), Eigen::Quaterniond::Identity());
  return t;
}

TEST(HostileIo, RerunIntoAFolderRemovesThePreviousEstimates) {
  const fs::path dir = Scratch("rerun");
  const ModeReport empty;  // named: a temporary trips GCC 12's -Wmaybe-uninitialized
  RunFolder three;
  three.truth = Line(0.0);
  for (const char* mode : {"glio", "lio", "lo"}) {
    three.report.runs.emplace_back(mode, empty);
    three.estimates.emplace_back(mode, Line(0.1));
  }
  WriteRunFolder(dir.string(), three, nullptr);
  ASSERT_TRUE(fs::exists(dir / "est_lo.tum"));
  RunFolder one;
  one.truth = Line(0.0);
  one.report.runs.emplace_back("glio", empty);
  one.estimates.emplace_back("glio", Line(0.2));
  WriteRunFolder(dir.string(), one, nullptr);
  EXPECT_TRUE(fs::exists(dir / "est.tum"));
  for (const char* stale : {"est_glio.tum", "est_lio.tum", "est_lo.tum"}) {
    EXPECT_FALSE(fs::exists(dir / stale)) << stale;
  }
  EXPECT_EQ(ReadRunFolder(dir.string()).estimates.size(), 1u);
}

}  // namespace
}  // namespace reports
