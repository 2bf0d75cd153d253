#include "config/service_config.hpp"

#include <sys/un.h>

#include <algorithm>
#include <set>

#include "config/joint_config.hpp"

namespace jointd {

namespace {

// Octal permission bits as a string ("0660"): a bare YAML 0660 would be read as decimal 660.
unsigned read_mode(YamlMap& m, std::string_view key, unsigned fallback) {
  if (!m.has(key)) return fallback;
  const std::string text = m.string(key);
  const bool octal = !text.empty() && text.size() <= 4 &&
                     std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '7'; });
  if (!octal)
    m.fail(key, "value '" + text + "' is not allowed; allowed: octal permission bits as a string, e.g. \"0660\"");
  return static_cast<unsigned>(std::stoul(text, nullptr, 8));
}

NamedTrajectory read_named_trajectory(YamlMap m, const std::vector<std::string>& joint_names, double control_period_s) {
  NamedTrajectory t;
  t.name = m.string("name");
  if (!is_valid_trajectory_name(t.name))
    m.fail("name", "value '" + t.name + "' is not allowed; allowed: 1 to 64 of the characters a-z A-Z 0-9 _ -");
  YamlList joints = m.list("joints");
  if (joints.size() == 0 || joints.size() > joint_names.size())
    joints.fail("expected 1 to " + std::to_string(joint_names.size()) + " joints, got " +
                std::to_string(joints.size()));
  std::set<std::size_t> seen;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    YamlMap j = joints.map(i);
    NamedTrajectoryJoint part;
    const std::string name = j.choice("joint", joint_names);
    part.joint =
        static_cast<std::size_t>(std::find(joint_names.begin(), joint_names.end(), name) - joint_names.begin());
    if (!seen.insert(part.joint).second) j.fail("joint", "joint '" + name + "' appears twice in this trajectory");
    YamlList moves = j.list("moves");
    if (moves.size() == 0) moves.fail("a joint of a trajectory needs at least one move");
    for (std::size_t k = 0; k < moves.size(); ++k) part.moves.push_back(read_move(moves.map(k), control_period_s));
    j.finish();
    t.joints.push_back(std::move(part));
  }
  m.finish();
  return t;
}

}  // namespace

const NamedTrajectory* ServiceSettings::find_trajectory(std::string_view name) const noexcept {
  for (const NamedTrajectory& t : trajectories)
    if (t.name == name) return &t;
  return nullptr;
}

ServiceSettings read_service_settings(YamlMap m, const std::vector<std::string>& joint_names, double control_period_s) {
  ServiceSettings s;
  s.socket_path = m.string_or("socket_path", s.socket_path);
  // sun_path holds the path and its terminating NUL.
  if (s.socket_path.empty() || s.socket_path.front() != '/' || s.socket_path.size() >= sizeof(sockaddr_un::sun_path))
    m.fail("socket_path", "value '" + s.socket_path + "' is not allowed; allowed: an absolute path of at most " +
                              std::to_string(sizeof(sockaddr_un::sun_path) - 1) + " bytes");
  s.socket_group = m.string_or("socket_group", s.socket_group);
  if (s.socket_group.empty()) m.fail("socket_group", "expected a group name");
  s.socket_mode = read_mode(m, "socket_mode", s.socket_mode);
  s.max_clients =
      static_cast<std::size_t>(m.integer_or("max_clients", static_cast<std::int64_t>(s.max_clients), 1, 64));
  s.idle_timeout_s = m.number_or("idle_timeout_s", s.idle_timeout_s, {0.1, 86400.0});
  s.max_requests_per_s = m.number_or("max_requests_per_s", s.max_requests_per_s, {0.1, 10000.0});
  s.request_burst =
      static_cast<std::size_t>(m.integer_or("request_burst", static_cast<std::int64_t>(s.request_burst), 1, 10000));
  s.move_while_moving = m.choice_or("move_while_moving", "refuse", {"refuse", "queue"}) == "queue"
                            ? MoveWhileMoving::queue
                            : MoveWhileMoving::refuse;
  s.max_queued_moves =
      static_cast<std::size_t>(m.integer_or("max_queued_moves", static_cast<std::int64_t>(s.max_queued_moves), 1, 64));
  if (m.has("max_queued_moves") && s.move_while_moving != MoveWhileMoving::queue)
    m.fail("max_queued_moves", "only with move_while_moving: queue");
  if (m.has("trajectories")) {
    YamlList list = m.list("trajectories");
    for (std::size_t i = 0; i < list.size(); ++i) {
      NamedTrajectory t = read_named_trajectory(list.map(i), joint_names, control_period_s);
      if (s.find_trajectory(t.name) != nullptr) list.map(i).fail("name", "duplicate trajectory name '" + t.name + "'");
      s.trajectories.push_back(std::move(t));
    }
  }
  m.finish();
  return s;
}

}  // namespace jointd
