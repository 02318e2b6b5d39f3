// The git commit the binary was built from: report.json's "git" key, of a run and of a replay.
#pragma once

#include <string>

namespace reports {

// The commit of the source tree at build time ("unknown" outside a checkout).
std::string GitCommit();

}  // namespace reports
