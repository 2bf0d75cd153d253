#include "config/config_paths.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace jointd {

std::string resolve_config_path(const std::string& config_file, const std::string& path) {
  if (path.empty()) return path;
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(config_file).parent_path() / p).string();
}

std::optional<std::string> output_directory_problem(const std::filesystem::path& directory) {
  std::error_code ec;
  const std::filesystem::path dir = directory.empty() ? std::filesystem::path(".") : directory;
  // The nearest part of the path that exists (the directory itself, or what would hold it), and
  // the missing ones below it, outermost first.
  std::vector<std::filesystem::path> missing;
  std::filesystem::path p = dir;
  while (!std::filesystem::exists(p, ec) && p.has_relative_path()) {
    missing.insert(missing.begin(), p);
    const std::filesystem::path parent = p.parent_path();
    p = parent.empty() ? std::filesystem::path(".") : parent;
  }
  if (!std::filesystem::exists(p, ec)) return p.string() + " does not exist";
  if (!std::filesystem::is_directory(p, ec)) return p.string() + " is not a directory";
  // Permissions do not tell (root passes access() on /proc, where nothing can be created): what
  // the run will do is tried, and undone.
  std::optional<std::string> problem;
  std::vector<std::filesystem::path> created;
  for (const std::filesystem::path& d : missing) {
    if (::mkdir(d.c_str(), 0755) != 0) {
      problem = d.string() + " cannot be created: " + std::strerror(errno);
      break;
    }
    created.push_back(d);
  }
  if (!problem) {
    std::string probe = (dir / ".jointd-check-XXXXXX").string();
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) {
      problem = "no file can be created in " + dir.string() + ": " + std::strerror(errno);
    } else {
      ::close(fd);
      ::unlink(probe.c_str());
    }
  }
  std::for_each(created.rbegin(), created.rend(), [](const std::filesystem::path& d) { ::rmdir(d.c_str()); });
  return problem;
}

void make_output_directory(const std::filesystem::path& directory, const std::string& what) {
  if (directory.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec)
    throw std::runtime_error("cannot create the directory " + directory.string() + " (" + what + "): " + ec.message());
  if (!std::filesystem::is_directory(directory, ec))
    throw std::runtime_error("cannot create the directory " + directory.string() + " (" + what +
                             "): " + std::strerror(ENOTDIR));
}

}  // namespace jointd
