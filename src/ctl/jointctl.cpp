#include "ctl/jointctl.hpp"

#include <cstdio>
#include <ostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "service/control_client.hpp"

namespace jointd::ctl {

namespace {

using nlohmann::json;
using service::Command;

constexpr const char* kDefaultSocket = "/run/jointd/control.sock";
// watch refreshes at 10 Hz: well under the server's default rate limit of 20 requests/s.
constexpr std::chrono::milliseconds kWatchPeriod{100};

std::string number(const json& v, const char* format) {
  if (!v.is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

std::string move_text(const json& move) {
  if (!move.is_object()) return "none";
  std::string text = move.contains("move_id") ? "#" + move["move_id"].dump() : "";
  if (move.contains("trajectory")) text += " trajectory " + move["trajectory"].get<std::string>();
  else text += " inline";
  text += " " + number(move.value("progress", json()), "%.0f") + "%";
  text += " of " + number(move.value("duration_s", json()), "%.2f") + " s";
  if (move.value("queued", 0) > 0) text += ", " + move["queued"].dump() + " queued";
  return text;
}

std::string fault_text(const json& fault) {
  if (!fault.is_object()) return "none";
  std::string text = fault.value("kind", "fault");
  if (fault.contains("joint")) text += " on " + fault["joint"].get<std::string>();
  if (fault.contains("message")) text += ": " + fault["message"].get<std::string>();
  return text;
}

void print_status(std::ostream& out, const json& r) {
  out << "state   " << r.value("state", "?") << "\n";
  out << "fault   " << fault_text(r.value("fault", json())) << "\n";
  out << "move    " << move_text(r.value("move", json())) << "\n";
  char line[160];
  std::snprintf(line, sizeof line, "joints  %-16s %14s %14s %12s\n", "name", "position_rad", "velocity_rad_s", "torque_nm");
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

std::string watch_line(const json& r) {
  std::string text = r.value("state", "?");
  const json fault = r.value("fault", json());
  if (fault.is_object()) text += " | fault " + fault_text(fault);
  text += " | move " + move_text(r.value("move", json()));
  for (const json& j : r.value("joints", json::array()))
    text += " | " + j.value("name", "?") + " " + number(j.value("position_rad", json()), "%+.3f") + " rad " +
            number(j.value("velocity_rad_s", json()), "%+.2f") + " rad/s " +
            number(j.value("torque_nm", json()), "%+.2f") + " Nm";
  return text;
}

void print_reply(std::ostream& out, const std::string& command, const json& reply) {
  if (command == "status") return print_status(out, reply);
  if (command == "move") {
    out << (reply.value("queued", false) ? "move queued" : "move started");
    if (reply.contains("move_id")) out << " as #" << reply["move_id"].dump();
    if (reply.contains("duration_s")) out << ", " << number(reply["duration_s"], "%.3f") << " s";
    out << "\n";
    return;
  }
  json fields = reply;
  fields.erase("id");
  fields.erase("ok");
  if (fields.empty()) out << "ok\n";
  else if (fields.size() == 1 && fields.contains("state")) out << "state " << fields["state"].get<std::string>() << "\n";
  else out << fields.dump(2) << "\n";
}

// Prints the reply and turns it into the exit code.
int report(std::ostream& out, std::ostream& err, const std::string& command, const json& reply, bool raw) {
  const bool ok = reply.value("ok", false);
  if (raw) out << reply.dump() << "\n";
  else if (ok) print_reply(out, command, reply);
  if (!ok) {
    err << "jointctl " << command << ": " << reply.value("error", std::string("error")) << ": "
        << reply.value("message", std::string("no message")) << "\n";
    return kExitRefused;
  }
  return kExitOk;
}

int watch(service::ControlClient& client, std::ostream& out, std::ostream& err, bool tty, bool raw, long count,
          const std::atomic<bool>& interrupted) {
  for (long n = 0; !interrupted.load() && (count <= 0 || n < count); ++n) {
    const json reply = client.request(service::StatusCommand{});
    if (!reply.value("ok", false)) {
      if (tty) out << "\n";
      return report(out, err, "watch", reply, raw);
    }
    if (raw) out << reply.dump() << "\n";
    else if (tty) out << "\r" << watch_line(reply) << "\x1b[K" << std::flush;
    else out << watch_line(reply) << "\n";
    // A plain sleep: SIGINT interrupts nothing here, the flag is read within one period.
    std::this_thread::sleep_for(kWatchPeriod);
  }
  if (tty) out << "\n";
  return kExitOk;
}

}  // namespace

int run_jointctl(int argc, const char* const* argv, std::ostream& out, std::ostream& err, bool out_is_terminal,
                 const std::atomic<bool>& interrupted) {
  CLI::App app{"jointctl: commands for a jointd running in service mode (docs/operating.md)"};
  app.require_subcommand(1);
  std::string socket_path = kDefaultSocket;
  bool raw = false;
  app.add_option("--socket", socket_path, "jointd's control socket")->capture_default_str();
  app.add_flag("--json", raw, "print the reply as it came, one JSON object per line");

  app.add_subcommand("status", "state, fault, joint positions, velocities and torques, the current move");
  CLI::App* move = app.add_subcommand("move", "start a configured trajectory, or move joints to angles");
  std::string trajectory;
  std::vector<std::size_t> joints;
  std::vector<double> targets_rad, durations_s;
  move->add_option("--trajectory", trajectory, "a trajectory named in the config's service block");
  move->add_option("--joint", joints, "joint index (repeat for several joints)");
  move->add_option("--to", targets_rad, "target angle, rad (one per --joint)");
  move->add_option("--in", durations_s, "duration, s (one per --joint)");
  app.add_subcommand("stop", "controlled stop, then hold");
  app.add_subcommand("estop", "the configured fault reaction, at once");
  app.add_subcommand("fault-reset", "clear a fault that is no longer present");
  app.add_subcommand("stats", "the loop's statistics, as of now");
  CLI::App* watch_cmd = app.add_subcommand("watch", "status refreshed at 10 Hz until Ctrl-C");
  long count = 0;
  watch_cmd->add_option("--count", count, "stop after this many refreshes (0: until Ctrl-C)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? kExitOk : kExitUsage;
  }
  const std::string name = app.get_subcommands().front()->get_name();

  Command command;
  if (name == "status") command = service::StatusCommand{};
  if (name == "stop") command = service::StopCommand{};
  if (name == "estop") command = service::EstopCommand{};
  if (name == "fault-reset") command = service::FaultResetCommand{};
  if (name == "stats") command = service::StatsCommand{};
  if (name == "move") {
    service::MoveCommand m;
    m.trajectory = trajectory;
    if (joints.size() != targets_rad.size() || joints.size() != durations_s.size()) {
      err << "jointctl move: give one --to and one --in per --joint\n";
      return kExitUsage;
    }
    if (trajectory.empty() == joints.empty()) {
      err << "jointctl move: give either --trajectory NAME or --joint J --to RAD --in S\n";
      return kExitUsage;
    }
    for (std::size_t i = 0; i < joints.size(); ++i) m.joints.push_back({joints[i], targets_rad[i], durations_s[i]});
    command = m;
  }

  try {
    service::ControlClient client(socket_path);
    if (name == "watch") return watch(client, out, err, out_is_terminal, raw, count, interrupted);
    return report(out, err, name, client.request(command), raw);
  } catch (const service::ClientError& e) {
    err << "jointctl: " << e.what() << "\n";
    return kExitUnreachable;
  }
}

}  // namespace jointd::ctl
