#include "ctl/jointctl.hpp"

#include <sys/ioctl.h>
#include <unistd.h>
#include <fstream>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/command_line.hpp"
#include "service/control_client.hpp"
#include "service/drive_text.hpp"

namespace jointd::ctl {

namespace {

using nlohmann::json;
using service::Command;

constexpr const char* kDefaultSocket = "/run/jointd/control.sock";
// watch refreshes at 10 Hz: well under the server's default rate limit of 20 requests/s.
constexpr std::chrono::milliseconds kWatchPeriod{100};
// How long fault-reset waits for the daemon's reset (enabling the drives, and on CAN their boot-up).
constexpr std::chrono::seconds kResetWait{30};

std::string number(const json& v, const char* format) {
  if (!v.is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

std::string move_text(const json& move) {
  if (!move.is_object()) return "none";
  std::string text = move.contains("move_id") ? "#" + move["move_id"].dump() : "";
  if (move.contains("trajectory"))
    text += " trajectory " + move["trajectory"].get<std::string>();
  else
    text += " inline";
  text += " " + number(move.value("progress", json()), "%.0f") + "%";
  if (move.value("duration_s", json()).is_number()) text += " of " + number(move["duration_s"], "%.2f") + " s";
  if (move.value("queued", 0) > 0) text += ", " + move["queued"].dump() + " queued";
  return text;
}

}  // namespace

// The daemon's message already names the kind and the joint ("following_error on joint shoulder
// at tick 4211: quick_stop"): print it alone, else build it from the fields.
std::string fault_text(const json& fault) {
  if (!fault.is_object()) return "none";
  const std::string kind = fault.value("kind", "fault");
  const std::string message =
      fault.contains("message") && fault["message"].is_string() ? fault["message"].get<std::string>() : "";
  std::string spoken = kind;  // "emergency stop at tick 3884: quick_stop" for emergency_stop
  std::replace(spoken.begin(), spoken.end(), '_', ' ');
  if (!message.empty() && (message.rfind(kind, 0) == 0 || message.rfind(spoken, 0) == 0)) return message;
  std::string text = kind;
  if (fault.contains("joint") && fault["joint"].is_string()) text += " on " + fault["joint"].get<std::string>();
  if (!message.empty()) text += ": " + message;
  return text;
}

namespace {

// watch's fault field: kind and joint only, the rest is `jointctl status`'s.
std::string short_fault_text(const json& fault) {
  std::string text = fault.value("kind", "fault");
  if (fault.contains("joint") && fault["joint"].is_string()) text += " " + fault["joint"].get<std::string>();
  return text;
}

void print_status(std::ostream& out, const json& r) {
  out << "state   " << r.value("state", "?") << "\n";
  out << "fault   " << fault_text(r.value("fault", json())) << "\n";
  out << "move    " << move_text(r.value("move", json())) << "\n";
  char line[160];
  std::snprintf(line, sizeof line, "joints  %-16s %14s %14s %12s\n", "name", "position_rad", "velocity_rad_s",
                "torque_nm");
  out << line;
  for (const json& j : r.value("joints", json::array())) {
    std::snprintf(line, sizeof line, "        %-16s %14s %14s %12s\n", j.value("name", "?").c_str(),
                  number(j.value("position_rad", json()), "%.4f").c_str(),
                  number(j.value("velocity_rad_s", json()), "%.4f").c_str(),
                  number(j.value("torque_nm", json()), "%.3f").c_str());
    out << line;
  }
  const json loop = r.value("loop", json::object());
  out << "loop    " << loop.value("cycles", 0) << " cycles, " << loop.value("overruns", 0) << " overruns\n";
}

}  // namespace

void print_drives(std::ostream& out, const json& r) {
  const json drives = r.value("drives", json::array());
  if (!drives.is_array() || drives.empty()) {
    out << "drives  none (the in-process plant: backend sim)\n";
    return;
  }
  char line[256];
  std::snprintf(line, sizeof line, "drives  %-16s %-8s %4s  %-22s %10s %4s %4s  %s\n", "joint", "bus", "node", "state",
                "statusword", "mode", "err", "last EMCY");
  out << line;
  for (const json& d : drives) {
    char word[16], reg[8];
    std::snprintf(word, sizeof word, "0x%04X", d.value("statusword", 0U));
    std::snprintf(reg, sizeof reg, "0x%02X", d.value("error_register", 0U));
    std::snprintf(line, sizeof line, "        %-16s %-8s %4d  %-22s %10s %4d %4s  %s\n", d.value("joint", "?").c_str(),
                  d.value("bus", "?").c_str(), d.value("node", 0), d.value("power_state", "?").c_str(), word,
                  d.value("mode_display", 0), reg, service::drive_emcy_text(d).c_str());
    out << line;
    out << "        " << service::drive_counters_text(d) << "\n";
  }
}

namespace {

std::string watch_line(const json& r) {
  std::string text = r.value("state", "?");
  const json fault = r.value("fault", json());
  if (fault.is_object()) text += " | fault " + short_fault_text(fault);
  text += " | move " + move_text(r.value("move", json()));
  for (const json& j : r.value("joints", json::array()))
    text += " | " + j.value("name", "?") + " " + number(j.value("position_rad", json()), "%+.3f") + " rad " +
            number(j.value("velocity_rad_s", json()), "%+.2f") + " rad/s " +
            number(j.value("torque_nm", json()), "%+.2f") + " Nm";
  return text;
}

void print_stats(std::ostream& out, const json& r) {
  out << "run     " << r.value("end", std::string("?")) << " (" << r.value("controller", std::string("?"))
      << " controller, " << r.value("sched_policy", std::string("?")) << ")\n";
  out << "loop    " << r.value("cycles", 0ULL) << " cycles, " << r.value("overruns", 0ULL) << " overruns ("
      << r.value("missed_periods", 0ULL) << " periods missed), " << r.value("saturated_ticks", 0ULL)
      << " saturated joint-ticks, " << r.value("io_problem_ticks", 0ULL) << " ticks with I/O trouble\n";
  out << "dropped " << r.value("telemetry_dropped", 0ULL) << " telemetry samples, " << r.value("events_dropped", 0ULL)
      << " events\n";
  for (const char* key : {"wake_latency_us", "compute_us"}) {
    const json d = r.value(key, json::object());
    if (!d.is_object() || d.empty()) continue;
    out << (std::string(key) == "compute_us" ? "compute " : "wake-up ") << "p50 "
        << number(d.value("p50", json()), "%.1f") << " us, p99 " << number(d.value("p99", json()), "%.1f")
        << " us, max " << number(d.value("max", json()), "%.1f") << " us\n";
  }
  char line[160];
  std::snprintf(line, sizeof line, "joints  %-16s %13s %13s %13s\n", "name", "E_max_rad", "RMSE_rad", "percent_error");
  const json joints = r.value("joints", json::array());
  if (joints.is_array() && !joints.empty()) {
    out << line;
    for (const json& j : joints) {
      std::snprintf(line, sizeof line, "        %-16s %13s %13s %13s\n", j.value("name", std::string("?")).c_str(),
                    number(j.value("e_max_rad", json()), "%.3e").c_str(),
                    number(j.value("rmse_rad", json()), "%.3e").c_str(),
                    number(j.value("percent_error", json()), "%.2f").c_str());
      out << line;
    }
  } else if (r.contains("e_max_rad")) {
    out << "E_max   " << number(r["e_max_rad"], "%.3e") << " rad (worst joint)\n";
  }
}

void print_reply(std::ostream& out, const std::string& command, const json& reply) {
  if (command == "status") return print_status(out, reply);
  if (command == "drives") return print_drives(out, reply);
  if (command == "stats") return print_stats(out, reply);
  if (command == "move" || command == "trajectory") {
    const bool queued = reply.value("queued", false);
    out << command << (queued ? " queued" : " started");
    if (reply.contains("move_id")) out << " as #" << reply["move_id"].dump();
    if (reply.value("duration_s", json()).is_number())
      out << ", " << number(reply["duration_s"], "%.3f") << " s";
    else if (queued)
      out << ", starts when the moves before it end";
    out << "\n";
    return;
  }
  if (command == "estop") {
    out << "emergency stop: " << reply.value("state", std::string("faulted"));
    if (reply.contains("reaction") && reply["reaction"].is_string())
      out << " (" << reply["reaction"].get<std::string>() << ")";
    out << "; jointctl fault-reset to go on\n";
    return;
  }
  json fields = reply;
  fields.erase("id");
  fields.erase("ok");
  if (fields.empty()) {
    out << "ok\n";
    return;
  }
  // Anything else: one "key value" line per field, never raw JSON (that is --json's).
  for (const auto& [key, value] : fields.items())
    out << key << " " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
}

// Prints the reply and turns it into the exit code.
int report(std::ostream& out, std::ostream& err, const std::string& command, const json& reply, bool raw) {
  const bool ok = reply.value("ok", false);
  // `drives` asks for status: its --json is the status's drives alone, as the field has them.
  if (raw && ok && command == "drives")
    out << reply.value("drives", json::array()).dump() << "\n";
  else if (raw)
    out << reply.dump() << "\n";
  else if (ok)
    print_reply(out, command, reply);
  if (!ok) {
    err << "jointctl " << command << ": " << reply.value("error", std::string("error")) << ": "
        << reply.value("message", std::string("no message")) << "\n";
    return kExitRefused;
  }
  return kExitOk;
}

// The terminal's width (TIOCGWINSZ on stdout, else $COLUMNS, else 80).
std::size_t terminal_columns() {
  winsize w{};
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  if (const char* c = std::getenv("COLUMNS")) {
    const long n = std::strtol(c, nullptr, 10);
    if (n > 0) return static_cast<std::size_t>(n);
  }
  return 80;
}

}  // namespace

std::string fit_to_width(const std::string& line, std::size_t columns) {
  // Characters, not bytes (UTF-8: joint names, "θ"); one column left free so that the terminal
  // does not wrap on the last one.
  const std::size_t room = columns > 1 ? columns - 1 : 1;
  std::size_t chars = 0;
  for (unsigned char c : line) chars += (c & 0xC0) != 0x80;
  if (chars <= room) return line;
  std::string out;
  std::size_t kept = 0;
  for (const char c : line) {
    const bool starts_char = (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    if (starts_char && ++kept > room - 1) break;
    out += c;
  }
  return out + "~";
}

namespace {

int watch(service::ControlClient& client, std::ostream& out, std::ostream& err, bool tty, bool raw, long count,
          const std::atomic<bool>& interrupted) {
  for (long n = 0; !interrupted.load() && (count <= 0 || n < count); ++n) {
    const json reply = client.request(service::StatusCommand{});
    if (!reply.value("ok", false)) {
      if (tty) out << "\n";
      return report(out, err, "watch", reply, raw);
    }
    // Flushed every refresh: a pipe or a file (fully buffered) gets each line as it is made.
    if (raw)
      out << reply.dump() << "\n";
    else if (tty)
      out << "\r" << fit_to_width(watch_line(reply), terminal_columns()) << "\x1b[K";
    else
      out << watch_line(reply) << "\n";
    out << std::flush;
    // A plain sleep: SIGINT interrupts nothing here, the flag is read within one period.
    std::this_thread::sleep_for(kWatchPeriod);
  }
  if (tty) out << "\n";
  return kExitOk;
}

// fault-reset answers `resetting` at once: the daemon's main thread runs the reset (the enable
// sequence) after it. For a person, wait for its outcome, polling status as watch does.
int fault_reset(service::ControlClient& client, std::ostream& out, std::ostream& err, bool raw) {
  json s = client.request(service::FaultResetCommand{});
  if (raw || !s.value("ok", false)) return report(out, err, "fault-reset", s, raw);
  const auto until = std::chrono::steady_clock::now() + kResetWait;
  while (s.value("state", std::string()) == "resetting" && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(kWatchPeriod);
    s = client.request(service::StatusCommand{});
    if (!s.value("ok", false)) return report(out, err, "fault-reset", s, raw);
  }
  const std::string state = s.value("state", std::string("?"));
  if (state == "resetting") {
    err << "jointctl fault-reset: still resetting after " << kResetWait.count()
        << " s; jointctl status shows when it is done\n";
    return kExitRefused;
  }
  if (state == "faulted") {
    const json& f = s.value("fault", json());
    err << "jointctl fault-reset: the reset failed: "
        << (f.is_object() && f.contains("reset_failed") ? f["reset_failed"].get<std::string>() : fault_text(f)) << "\n";
    return kExitRefused;
  }
  out << "fault reset: state " << state << "\n";
  return kExitOk;
}

}  // namespace

namespace {

// A --joint value: an index ("0") or a joint name ("shoulder"), resolved against the joints the
// daemon's status lists. Returns the message of a usage error, or nothing.
std::optional<std::string> resolve_joint(const std::string& text, const json& status_joints, std::size_t& index) {
  const bool digits =
      !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
  const std::size_t count = status_joints.is_array() ? status_joints.size() : 0;
  if (digits) {
    // No wrap-around: "-1" is not digits, and a huge number is too large.
    if (text.size() > 3 || std::stoul(text) >= kMaxJoints)
      return "--joint " + text + ": allowed: a joint index 0 to " + std::to_string(kMaxJoints - 1) + " or a joint name";
    index = std::stoul(text);
    return std::nullopt;
  }
  std::string names;
  for (std::size_t j = 0; j < count; ++j) {
    const std::string name = status_joints[j].value("name", std::string());
    if (name == text) {
      index = j;
      return std::nullopt;
    }
    names += (names.empty() ? "" : ", ") + name;
  }
  return "--joint " + text + ": no such joint; allowed: an index or one of " + (names.empty() ? "(none)" : names);
}

// The trajectory command of a JSON file of waypoints ({joint_names, waypoints}), checked as the
// daemon's parser checks a request; or the usage error's message. JSON only: jointctl is the
// socket's client and links no YAML reader (docs/design.md, "Layers").
std::variant<service::TrajectoryCommand, std::string> read_trajectory_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return path + ": cannot open the file";
  json request = json::parse(in, nullptr, false);
  if (request.is_discarded()) return path + ": not valid JSON";
  if (!request.is_object())
    return path + ": allowed: a map {joint_names (optional), waypoints: [{t_s, positions_rad, velocities_rad_s}]}";
  request["cmd"] = "trajectory";
  request["id"] = 0;
  const service::ParsedRequest parsed =
      service::parse_request(request.dump(-1, ' ', false, json::error_handler_t::replace));
  if (const auto* e = std::get_if<service::ProtocolError>(&parsed.body)) return path + ": " + e->message;
  return std::get<service::TrajectoryCommand>(std::get<Command>(parsed.body));
}

bool is_index(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

int run_jointctl(int argc, const char* const* argv, std::ostream& out, std::ostream& err, bool out_is_terminal,
                 const std::atomic<bool>& interrupted) {
  CLI::App app{"jointctl: commands for a jointd running in service mode (docs/operating.md)", "jointctl"};
  app.require_subcommand(1);
  std::string socket_path = kDefaultSocket;
  bool raw = false;
  // Before or after the command (each subcommand falls through to these), or $JOINTD_SOCKET.
  app.add_option("--socket", socket_path, "jointd's control socket (or $JOINTD_SOCKET)")
      ->envname("JOINTD_SOCKET")
      ->capture_default_str();
  app.add_flag("--json", raw, "print the reply as it came, one JSON object per line");
  add_version_flag(app, "jointctl");

  app.add_subcommand("status", "state, fault, joint positions, velocities and torques, the current move");
  CLI::App* move = app.add_subcommand("move", "start a configured trajectory, or move joints to angles");
  std::string trajectory;
  std::vector<std::string> joints;
  std::vector<double> targets_rad, durations_s;
  move->add_option("--trajectory", trajectory, "a trajectory named in the config's service block");
  move->add_option("--joint", joints, "joint index or name (repeat for several joints)");
  move->add_option("--to", targets_rad, "target angle, rad (one per --joint)");
  move->add_option("--in", durations_s, "duration, s (one per --joint)");
  CLI::App* trajectory_cmd =
      app.add_subcommand("trajectory", "follow timed waypoints from a JSON file (docs/operating.md)");
  std::string trajectory_file;
  trajectory_cmd
      ->add_option("FILE", trajectory_file,
                   "{joint_names (optional), waypoints: [{t_s, positions_rad, "
                   "velocities_rad_s (optional)}]}")
      ->required();
  app.add_subcommand("stop", "controlled stop, then hold");
  app.add_subcommand("estop", "the configured fault reaction, at once");
  app.add_subcommand("fault-reset", "clear a fault that is no longer present");
  app.add_subcommand("stats", "the loop's statistics, as of now");
  app.add_subcommand("drives", "each drive: CiA 402 state, statusword, last EMCY, the master's counters, latency");
  CLI::App* watch_cmd = app.add_subcommand("watch", "status refreshed at 10 Hz until Ctrl-C");
  long count = 0;
  watch_cmd->add_option("--count", count, "stop after this many refreshes (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  for (CLI::App* sub : app.get_subcommands({})) sub->fallthrough();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return command_line_exit(app, e, "jointctl", out, err);
  }
  const std::string name = app.get_subcommands().front()->get_name();
  auto usage = [&](const std::string& message) {
    err << "jointctl " << name << ": " << message << " (see jointctl " << name << " --help)\n";
    return kExitUsage;
  };

  Command command;
  if (name == "status" || name == "drives") command = service::StatusCommand{};
  if (name == "stop") command = service::StopCommand{};
  if (name == "estop") command = service::EstopCommand{};
  if (name == "fault-reset") command = service::FaultResetCommand{};
  if (name == "stats") command = service::StatsCommand{};
  if (name == "trajectory") {
    auto t = read_trajectory_file(trajectory_file);
    if (const auto* problem = std::get_if<std::string>(&t)) return usage(*problem);
    command = std::get<service::TrajectoryCommand>(t);
  }
  if (name == "move") {
    if (joints.size() != targets_rad.size() || joints.size() != durations_s.size())
      return usage("give one --to and one --in per --joint");
    if (trajectory.empty() == joints.empty())
      return usage("give either --trajectory NAME or --joint J --to RAD --in S");
    // What the daemon would refuse anyway, refused here with the option's name (and "nan" never
    // reaches it).
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (!std::isfinite(targets_rad[i]) || std::abs(targets_rad[i]) > kMaxAngleRad)
        return usage("--to " + CLI::detail::to_string(targets_rad[i]) + ": allowed: a finite angle within ±" +
                     number(kMaxAngleRad, "%g") + " rad");
      if (!std::isfinite(durations_s[i]) || durations_s[i] <= 0.0 || durations_s[i] > service::kMaxMoveDurationS)
        return usage("--in " + CLI::detail::to_string(durations_s[i]) + ": allowed: a finite duration in (0, " +
                     number(service::kMaxMoveDurationS, "%g") + "] s");
      if (std::count(joints.begin(), joints.end(), joints[i]) > 1)
        return usage("--joint " + joints[i] + " given twice");
      // A number that is no index (-1, +2, 1e3, 99): refused here, without asking the daemon
      // (a joint name never looks like a number).
      const std::string& j = joints[i];
      char* end = nullptr;
      (void)std::strtod(j.c_str(), &end);
      const bool numeric = !j.empty() && end == j.c_str() + j.size();
      if ((numeric && !is_index(j)) || (is_index(j) && (j.size() > 3 || std::stoul(j) >= kMaxJoints)))
        return usage("--joint " + j + ": allowed: a joint index 0 to " + std::to_string(kMaxJoints - 1) +
                     " or a joint name");
    }
  }

  try {
    service::ControlClient client(socket_path);
    if (name == "watch") return watch(client, out, err, out_is_terminal, raw, count, interrupted);
    if (name == "fault-reset") return fault_reset(client, out, err, raw);
    if (name == "move") {
      service::MoveCommand m;
      m.trajectory = trajectory;
      // Names are resolved against the daemon's own list of joints (status), indexes as given.
      json status_joints = json::array();
      if (!std::all_of(joints.begin(), joints.end(), is_index)) {
        const json status = client.request(service::StatusCommand{});
        if (!status.value("ok", false)) return report(out, err, "move", status, raw);
        status_joints = status.value("joints", json::array());
      }
      for (std::size_t i = 0; i < joints.size(); ++i) {
        std::size_t index = 0;
        if (const auto problem = resolve_joint(joints[i], status_joints, index)) return usage(*problem);
        for (const service::JointMove& earlier : m.joints)
          if (earlier.joint == index) return usage("--joint " + joints[i] + ": that joint is already given");
        m.joints.push_back({index, targets_rad[i], durations_s[i]});
      }
      command = m;
    }
    return report(out, err, name, client.request(command), raw);
  } catch (const service::ClientError& e) {
    err << "jointctl: " << e.what() << "\n";
    return kExitUnreachable;
  }
}

}  // namespace jointd::ctl
