#include "reports/git_commit.h"

#include "glio_git_commit.h"  // generated at build time: GLIO_GIT_COMMIT

namespace reports {

std::string GitCommit() { return GLIO_GIT_COMMIT; }

}  // namespace reports
