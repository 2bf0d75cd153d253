// jointd-simdrive's config loader and its --inject parser on arbitrary bytes: a config, or
// ConfigError naming the file (or the --inject text). Anything else is a bug.
#include <cstdlib>
#include <string_view>

#include "config/config_error.hpp"
#include "config/simdrive_config.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const jointd::fuzz::InputFile file;
  const std::string& path = file.write(data, size);
  using jointd::simdrive::SimDriveConfig;
  try {
    const SimDriveConfig config = jointd::simdrive::load_simdrive_config(path);
    if (config.nodes.empty() || config.faults.size() != config.nodes.size()) std::abort();
  } catch (const jointd::ConfigError& e) {
    jointd::fuzz::require_names_file(e.what(), path);
  }
  // The same bytes as the text of one --inject option, against the default single node.
  SimDriveConfig one_node;
  one_node.nodes.push_back({.node_id = *jointd::can::NodeId::from(1)});
  one_node.faults.resize(1);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    jointd::simdrive::add_injected_fault(one_node, text);
  } catch (const jointd::ConfigError& e) {
    if (!std::string_view(e.what()).starts_with("--inject '")) std::abort();
  }
  return 0;
}
