#include "app/version.hpp"

namespace jointd {

const char* version() { return JOINTD_VERSION; }
const char* git_commit() { return JOINTD_GIT_COMMIT; }
std::string version_line(const std::string& program) {
  return program + " " + version() + " (git " + git_commit() + ")";
}

}  // namespace jointd
