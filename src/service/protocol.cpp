#include "service/protocol.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

namespace jointd::service {

namespace {

using nlohmann::json;

struct CommandInfo {
  std::string_view name;
  std::vector<std::string_view> fields;  // besides id and cmd
};

// In the order of Command's alternatives.
const std::array<CommandInfo, std::variant_size_v<Command>>& commands() {
  static const std::array<CommandInfo, std::variant_size_v<Command>> table{{
      {"status", {}},
      {"move", {"trajectory", "joints"}},
      {"stop", {}},
      {"estop", {}},
      {"fault-reset", {}},
      {"stats", {}},
      {"trajectory", {"joint_names", "waypoints"}},
  }};
  return table;
}

constexpr std::array<std::string_view, 10> kErrorNames{
    "bad_json", "bad_field",     "unknown_command",  "line_too_long", "busy",
    "rejected", "not_permitted", "too_many_clients", "idle_timeout",  "internal"};

// Thrown inside the parser only, to leave a nested check with its message.
struct Invalid {
  ProtocolError error;
};

[[noreturn]] void bad_field(const std::string& message) { throw Invalid{{ErrorCode::bad_field, message}}; }

std::string join(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

std::string type_of(const json& v) { return v.type_name(); }

// A JSON value for a message, short enough for one reply whatever the client sent.
std::string shown(const json& v) {
  std::string text = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

std::string shown_name(const std::string& name) { return name.size() > 40 ? name.substr(0, 37) + "..." : name; }

double finite_number(const json& object, const std::string& path, std::string_view key, double min, bool min_exclusive,
                     double max, std::string_view unit) {
  const std::string where = path + std::string(key);
  const auto it = object.find(key);
  const std::string allowed = std::string("a number in ") + (min_exclusive ? "(" : "[") + json(min).dump() + ", " +
                              json(max).dump() + "] " + std::string(unit);
  if (it == object.end()) bad_field("missing field '" + where + "': " + allowed);
  if (!it->is_number()) bad_field("'" + where + "' is a " + type_of(*it) + "; allowed: " + allowed);
  const double v = it->get<double>();
  if (!std::isfinite(v) || v < min || (min_exclusive && v == min) || v > max)
    bad_field("'" + where + "' is " + shown(*it) + "; allowed: " + allowed);
  return v;
}

void only_fields(const json& object, const std::string& path, const std::vector<std::string_view>& allowed,
                 std::string_view what) {
  for (const auto& item : object.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || item.key() == a;
    if (!known)
      bad_field("unknown field '" + path + shown_name(item.key()) + "' for " + std::string(what) +
                "; allowed: " + join(allowed));
  }
}

JointMove read_joint_move(const json& v, std::size_t index) {
  const std::string path = "joints[" + std::to_string(index) + "].";
  if (!v.is_object())
    bad_field("'joints[" + std::to_string(index) + "]' is a " + type_of(v) +
              "; allowed: an object {joint, target_rad, duration_s}");
  only_fields(v, path, {"joint", "target_rad", "duration_s"}, "a joint of a move");
  JointMove m;
  const auto joint = v.find("joint");
  const std::string joint_allowed = "an integer joint index 0 to " + std::to_string(kMaxJoints - 1);
  if (joint == v.end()) bad_field("missing field '" + path + "joint': " + joint_allowed);
  if (!joint->is_number_integer() || joint->get<std::int64_t>() < 0 ||
      joint->get<std::int64_t>() >= static_cast<std::int64_t>(kMaxJoints))
    bad_field("'" + path + "joint' is " + shown(*joint) + "; allowed: " + joint_allowed);
  m.joint = joint->get<std::size_t>();
  m.target_rad = finite_number(v, path, "target_rad", -kMaxAngleRad, false, kMaxAngleRad, "rad");
  m.duration_s = finite_number(v, path, "duration_s", 0.0, true, kMaxMoveDurationS, "s");
  return m;
}

MoveCommand read_move(const json& request) {
  MoveCommand move;
  const auto trajectory = request.find("trajectory");
  const auto joints = request.find("joints");
  if ((trajectory == request.end()) == (joints == request.end()))
    bad_field(
        "a move needs exactly one of 'trajectory' (a configured trajectory's name) or 'joints' "
        "(a list of {joint, target_rad, duration_s})");
  if (trajectory != request.end()) {
    if (!trajectory->is_string() || !is_valid_trajectory_name(trajectory->get_ref<const std::string&>()))
      bad_field("'trajectory' is " + shown(*trajectory) + "; allowed: a name of 1 to " +
                std::to_string(kMaxTrajectoryNameBytes) + " of the characters a-z A-Z 0-9 _ -");
    move.trajectory = trajectory->get<std::string>();
    return move;
  }
  if (!joints->is_array() || joints->empty() || joints->size() > kMaxJoints)
    bad_field("'joints' is " + shown(*joints) + "; allowed: a list of 1 to " + std::to_string(kMaxJoints) +
              " objects {joint, target_rad, duration_s}");
  std::set<std::size_t> seen;
  for (std::size_t i = 0; i < joints->size(); ++i) {
    move.joints.push_back(read_joint_move((*joints)[i], i));
    if (!seen.insert(move.joints.back().joint).second)
      bad_field("'joints[" + std::to_string(i) + "].joint' is " + std::to_string(move.joints.back().joint) +
                " again; allowed: each joint once per move");
  }
  return move;
}

std::vector<double> read_numbers(const json& w, const std::string& path, std::string_view key) {
  const auto it = w.find(key);
  const std::string where = path + std::string(key);
  const std::string allowed = "a list of 1 to " + std::to_string(kMaxJoints) + " numbers, one per joint";
  if (it == w.end()) bad_field("missing field '" + where + "': " + allowed);
  if (!it->is_array() || it->empty() || it->size() > kMaxJoints)
    bad_field("'" + where + "' is " + shown(*it) + "; allowed: " + allowed);
  std::vector<double> values;
  for (std::size_t j = 0; j < it->size(); ++j) {
    if (!(*it)[j].is_number())
      bad_field("'" + where + "[" + std::to_string(j) + "]' is a " + type_of((*it)[j]) + "; allowed: a number");
    values.push_back((*it)[j].get<double>());
  }
  return values;
}

TrajectoryCommand read_trajectory(const json& request) {
  TrajectoryCommand t;
  if (const auto names = request.find("joint_names"); names != request.end()) {
    const std::string allowed = "a list of 1 to " + std::to_string(kMaxJoints) + " distinct joint names";
    if (!names->is_array() || names->empty() || names->size() > kMaxJoints)
      bad_field("'joint_names' is " + shown(*names) + "; allowed: " + allowed);
    for (std::size_t i = 0; i < names->size(); ++i) {
      const json& n = (*names)[i];
      if (!n.is_string() || n.get_ref<const std::string&>().empty())
        bad_field("'joint_names[" + std::to_string(i) + "]' is " + shown(n) + "; allowed: " + allowed);
      if (std::find(t.joint_names.begin(), t.joint_names.end(), n.get<std::string>()) != t.joint_names.end())
        bad_field("'joint_names[" + std::to_string(i) + "]' is " + shown(n) + " again; allowed: " + allowed);
      t.joint_names.push_back(n.get<std::string>());
    }
  }
  const auto points = request.find("waypoints");
  const std::string allowed =
      "a list of 2 to " + std::to_string(kMaxWaypoints) + " objects {t_s, positions_rad, velocities_rad_s (optional)}";
  if (points == request.end()) bad_field("missing field 'waypoints': " + allowed);
  if (!points->is_array() || points->size() < 2 || points->size() > kMaxWaypoints)
    bad_field("'waypoints' is " + shown(*points) + "; allowed: " + allowed);
  for (std::size_t i = 0; i < points->size(); ++i) {
    const json& w = (*points)[i];
    const std::string path = "waypoints[" + std::to_string(i) + "].";
    if (!w.is_object())
      bad_field("'waypoints[" + std::to_string(i) + "]' is a " + type_of(w) + "; allowed: " + allowed);
    only_fields(w, path, {"t_s", "positions_rad", "velocities_rad_s"}, "a waypoint");
    Waypoint p;
    p.t_s = finite_number(w, path, "t_s", 0.0, false, kMaxDurationS, "s");
    p.positions_rad = read_numbers(w, path, "positions_rad");
    if (w.contains("velocities_rad_s")) p.velocities_rad_s = read_numbers(w, path, "velocities_rad_s");
    t.waypoints.push_back(std::move(p));
  }
  return t;
}

// Refuses a line nested deeper than kMaxRequestDepth (brackets outside strings), before parsing.
bool too_deep(std::string_view line) noexcept {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : line) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxRequestDepth) return true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return false;
}

template <std::size_t I = 0>
Command make_command(std::size_t index, const json& request) {
  if constexpr (I < std::variant_size_v<Command>) {
    using T = std::variant_alternative_t<I, Command>;
    if (index != I) return make_command<I + 1>(index, request);
    if constexpr (std::is_same_v<T, MoveCommand>) {
      return read_move(request);
    } else if constexpr (std::is_same_v<T, TrajectoryCommand>) {
      return read_trajectory(request);
    } else {
      return T{};
    }
  } else {
    throw Invalid{{ErrorCode::internal, "no such command"}};
  }
}

RequestId read_id(const json& request) {
  const auto id = request.find("id");
  if (id == request.end() || !id->is_number_unsigned() || id->get<std::uint64_t>() > kMaxRequestId) return std::nullopt;
  return id->get<std::uint64_t>();
}

Command read_command(const json& request, RequestId id) {
  const auto id_field = request.find("id");
  const std::string id_allowed = "an integer 0 to " + std::to_string(kMaxRequestId);
  if (id_field == request.end()) bad_field("missing field 'id': " + id_allowed);
  if (!id) bad_field("'id' is " + shown(*id_field) + "; allowed: " + id_allowed);
  const auto cmd = request.find("cmd");
  const std::string names = join([] {
    std::vector<std::string_view> n;
    for (const auto& c : commands()) n.push_back(c.name);
    return n;
  }());
  if (cmd == request.end()) bad_field("missing field 'cmd': one of " + names);
  if (!cmd->is_string()) bad_field("'cmd' is a " + type_of(*cmd) + "; allowed: one of " + names);
  const std::string& name = cmd->get_ref<const std::string&>();
  for (std::size_t i = 0; i < commands().size(); ++i) {
    if (commands()[i].name != name) continue;
    std::vector<std::string_view> allowed{"id", "cmd"};
    allowed.insert(allowed.end(), commands()[i].fields.begin(), commands()[i].fields.end());
    only_fields(request, "", allowed, "'" + name + "'");
    return make_command(i, request);
  }
  throw Invalid{{ErrorCode::unknown_command, "unknown command " + shown(*cmd) + "; allowed: one of " + names}};
}

json command_fields(const Command& command) {
  json fields = json::object();
  if (const auto* move = std::get_if<MoveCommand>(&command)) {
    if (!move->trajectory.empty()) fields["trajectory"] = move->trajectory;
    for (const JointMove& m : move->joints)
      fields["joints"].push_back({{"joint", m.joint}, {"target_rad", m.target_rad}, {"duration_s", m.duration_s}});
  }
  if (const auto* t = std::get_if<TrajectoryCommand>(&command)) {
    if (!t->joint_names.empty()) fields["joint_names"] = t->joint_names;
    for (const Waypoint& w : t->waypoints) {
      json point{{"t_s", w.t_s}, {"positions_rad", w.positions_rad}};
      if (!w.velocities_rad_s.empty()) point["velocities_rad_s"] = w.velocities_rad_s;
      fields["waypoints"].push_back(point);
    }
  }
  fields["cmd"] = commands()[command.index()].name;
  return fields;
}

std::string line_of(const json& object) { return object.dump(-1, ' ', false, json::error_handler_t::replace) + "\n"; }

json id_json(RequestId id) { return id ? json(*id) : json(nullptr); }

}  // namespace

std::string_view to_string(ErrorCode code) noexcept { return kErrorNames[static_cast<std::size_t>(code)]; }

std::optional<ErrorCode> error_code_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kErrorNames.size(); ++i)
    if (kErrorNames[i] == name) return static_cast<ErrorCode>(i);
  return std::nullopt;
}

std::vector<std::string> command_names() {
  std::vector<std::string> names;
  for (const auto& c : commands()) names.emplace_back(c.name);
  return names;
}

ParsedRequest parse_request(std::string_view line) noexcept {
  ParsedRequest out{std::nullopt, ProtocolError{}};
  try {
    if (line.size() > kMaxRequestBytes) {
      out.body = ProtocolError{ErrorCode::line_too_long, "request of " + std::to_string(line.size()) +
                                                             " bytes; allowed: at most " +
                                                             std::to_string(kMaxRequestBytes) + " bytes per line"};
      return out;
    }
    if (too_deep(line)) {
      out.body = ProtocolError{ErrorCode::bad_json, "nested deeper than " + std::to_string(kMaxRequestDepth) +
                                                        " levels; allowed: one JSON object per line, at most " +
                                                        std::to_string(kMaxRequestDepth) + " levels deep"};
      return out;
    }
    const json request = json::parse(line, nullptr, false);
    if (request.is_discarded() || !request.is_object()) {
      out.body =
          ProtocolError{ErrorCode::bad_json,
                        request.is_discarded() ? "not valid JSON; allowed: one JSON object per line"
                                               : "a JSON " + type_of(request) + "; allowed: one JSON object per line"};
      return out;
    }
    out.id = read_id(request);
    out.body = read_command(request, out.id);
  } catch (const Invalid& invalid) {
    out.body = invalid.error;
  } catch (const std::exception& e) {  // std::bad_alloc: refuse the request rather than the process
    out.body = ProtocolError{ErrorCode::internal, e.what()};
  }
  return out;
}

std::string ok_reply(RequestId id, const json& payload) {
  json reply = payload.is_object() ? payload : json::object();
  reply["id"] = id_json(id);
  reply["ok"] = true;
  reply.erase("error");
  reply.erase("message");
  return line_of(reply);
}

std::string error_reply(RequestId id, const ProtocolError& error) {
  return line_of({{"id", id_json(id)}, {"ok", false}, {"error", to_string(error.code)}, {"message", error.message}});
}

std::string request_line(std::uint64_t id, const Command& command) {
  json request = command_fields(command);
  request["id"] = id;
  return line_of(request);
}

}  // namespace jointd::service
