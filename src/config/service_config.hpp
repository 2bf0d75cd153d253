#pragma once
// The `service:` block of a jointd config (mode: service): where the control socket is, who may
// use it, how much a client may ask, what a move during a move does, and the named trajectories
// a `move` command may run. docs/config.md lists every key, docs/operating.md the protocol.
// Start-up only; throws ConfigError (file:line:column, key path, what is allowed).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "config/yaml_reader.hpp"
#include "trajectory/trajectory_table.hpp"
#include "util/identifier.hpp"  // is_valid_trajectory_name: the rule the protocol shares

namespace jointd {

enum class MoveWhileMoving { refuse, queue };

/// One joint's part of a named trajectory: its moves, done one after the other from wherever the
/// joint is when the trajectory starts (service mode holds the measured position).
struct NamedTrajectoryJoint {
  std::size_t joint = 0;  ///< index into the config's joints
  std::vector<MoveSpec> moves;
};

struct NamedTrajectory {
  std::string name;
  std::vector<NamedTrajectoryJoint> joints;  ///< distinct joints; the others hold
};

struct ServiceSettings {
  std::string socket_path = "/run/jointd/control.sock";
  /// The socket's group when it exists; otherwise the process's own group, with a warning.
  std::string socket_group = "jointd";
  unsigned socket_mode = 0660;  ///< permission bits of the socket file
  std::size_t max_clients = 8;  ///< one more is told too_many_clients and closed
  /// A client that sends no complete request for this long is told idle_timeout and closed.
  double idle_timeout_s = 30.0;
  /// Per client, a token bucket of this rate and burst: requests beyond it get `busy`.
  double max_requests_per_s = 20.0;
  std::size_t request_burst = 20;
  /// Bytes of replies a client may leave unread before it is dropped (not configurable in YAML:
  /// it only has to hold a few replies, the largest being a status of 8 joints, under 2 KiB).
  std::size_t max_output_bytes = 64 * 1024;
  MoveWhileMoving move_while_moving = MoveWhileMoving::refuse;
  std::size_t max_queued_moves = 4;  ///< with move_while_moving: queue; more are refused as busy
  std::vector<NamedTrajectory> trajectories;

  /// The trajectory of that name, or nullptr.
  const NamedTrajectory* find_trajectory(std::string_view name) const noexcept;
};

/// Reads and validates the block. `joint_names` are the config's joints (a named trajectory
/// refers to them by name or index); `control_period_s` bounds a move's duration from below.
ServiceSettings read_service_settings(YamlMap map, const std::vector<std::string>& joint_names,
                                      double control_period_s);

}  // namespace jointd
