#include "config/flight_recorder_config.hpp"

#include "config/config_paths.hpp"

namespace jointd {

FlightRecorderSettings read_flight_recorder_settings(YamlMap m) {
  FlightRecorderSettings s;
  // Relative to the config file, not the working directory (config/config_paths.hpp).
  s.directory = resolve_config_path(m.where().file(), m.string_or("directory", s.directory));
  // The buffer holds (pre + post) / period samples of ~0.5 kB each, preallocated and locked in
  // memory with the rest: 60 s at 1 kHz is 34 MB, the most an arm controller should give it.
  s.pre_fault_s = m.number_or("pre_fault_s", s.pre_fault_s, {0.0, 60.0});
  s.post_fault_s = m.number_or("post_fault_s", s.post_fault_s, {0.0, 10.0});
  m.finish();
  return s;
}

}  // namespace jointd
