#pragma once
// Paths named in a config file, and the output directories they point into. A relative path
// in a config means relative to the directory of that config file (as joints[].model_file
// always did), never to the working directory of whoever started the program: the same file
// writes to the same place from anywhere. Start-up only; not real-time.

#include <filesystem>
#include <optional>
#include <string>

namespace jointd {

/// `path` as written in the config file `config_file`: an absolute or empty path unchanged, a
/// relative one prefixed with the config file's directory ("config/sim.yaml" + "../out/x.csv"
/// gives "config/../out/x.csv").
std::string resolve_config_path(const std::string& config_file, const std::string& path);

/// Why files could not be created in `directory`, or nullopt when they can. Tried: the missing
/// directories are created and a file in it, then all of it removed again, so that nothing is
/// left behind ("/proc/nope cannot be created: No such file or directory").
std::optional<std::string> output_directory_problem(const std::filesystem::path& directory);

/// Creates `directory` and its missing parents (nothing when it exists). Throws
/// std::runtime_error naming the directory and errno's text ("cannot create the directory
/// out/x (telemetry.csv_path): Permission denied"); `what` says which setting wanted it.
void make_output_directory(const std::filesystem::path& directory, const std::string& what);

}  // namespace jointd
