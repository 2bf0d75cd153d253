#pragma once
// The config loaders read files (config/yaml_reader.hpp load_yaml_file), and their messages name
// the file: so each fuzz input is written to one file per fuzzing process, overwritten by every
// input and removed at exit, and loaded from there, exactly as jointd --check-config would.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace jointd::fuzz {

class InputFile {
 public:
  InputFile()
      : path_((std::filesystem::temp_directory_path() / ("jointd-fuzz-" + std::to_string(::getpid()) + ".yaml"))
                  .string()) {}
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Replaces the file's contents with the input; returns its path.
  const std::string& write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) {
      std::perror(path_.c_str());  // the fuzzer's own trouble, not a finding
      std::abort();
    }
    return path_;
  }

 private:
  std::string path_;
};

/// A ConfigError's message must start with the file it names ("FILE:LINE:COL: ..." or
/// "FILE: cannot open the file"); anything else is a finding.
inline void require_names_file(const std::string& message, const std::string& path) {
  if (message.compare(0, path.size(), path) != 0 || message.size() <= path.size() || message[path.size()] != ':') {
    std::fprintf(stderr, "ConfigError without the file name: %s\n", message.c_str());
    std::abort();
  }
}

}  // namespace jointd::fuzz
