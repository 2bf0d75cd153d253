#pragma once
// What `--version` prints for every program of the project: the release (CMakeLists.txt's
// project VERSION) and the commit it was built from (`git describe --always --dirty` when CMake
// configured the build tree; "unknown" outside a git checkout, e.g. a source tarball).

#include <string>

namespace jointd {

/// "0.1.0"
const char* version();
/// "ba6f43b", "v0.1.0-3-gba6f43b-dirty" or "unknown"
const char* git_commit();
/// "<program> <version> (git <commit>)", one line without a line end.
std::string version_line(const std::string& program);

}  // namespace jointd
