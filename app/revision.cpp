// io::git_revision(): the source tree's commit this build was made from, as outputs name
// it for provenance ("-dirty" with uncommitted changes; cmake/git_revision.cmake).
#include "app/output.hpp"
#include "icarus_git_revision.hpp"

namespace icarus::io {

const char* git_revision() { return ICARUS_GIT_REVISION; }

}  // namespace icarus::io
