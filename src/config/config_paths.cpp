#include "config/config_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace jointd {

std::string resolve_config_path(const std::string& config_file, const std::string& path) {
  if (path.empty()) return path;
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(config_file).parent_path() / p).string();
}

std::optional<std::string> output_directory_problem(const std::filesystem::path& directory) {
  std::error_code ec;
  std::filesystem::path p = directory.empty() ? std::filesystem::path(".") : directory;
  // The nearest part of the path that exists: the directory itself, or what would hold it.
  while (!std::filesystem::exists(p, ec) && p.has_relative_path()) {
    const std::filesystem::path parent = p.parent_path();
    p = parent.empty() ? std::filesystem::path(".") : parent;
  }
  if (!std::filesystem::exists(p, ec)) return p.string() + " does not exist";
  if (!std::filesystem::is_directory(p, ec)) return p.string() + " is not a directory";
  if (::access(p.c_str(), W_OK | X_OK) != 0) return p.string() + ": " + std::strerror(errno);
  return std::nullopt;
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
