#include "config/daemon_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "config/joint_config.hpp"
#include "config/yaml_reader.hpp"
#include "model/joint_array.hpp"
#include "sim/lockstep_plant.hpp"

namespace jointd {

namespace {

RealtimeSettings read_realtime(YamlMap m) {
  RealtimeSettings r;
  r.enforce = m.choice_or("policy", "enforce", {"enforce", "ignore"}) == "enforce";
  r.priority = static_cast<int>(m.integer_or("priority", r.priority, 1, 99));
  if (m.has("cpu_affinity")) {
    YamlList cpus = m.list("cpu_affinity");
    for (std::size_t i = 0; i < cpus.size(); ++i) r.cpu_affinity.push_back(static_cast<int>(cpus.integer(i, 0, 1023)));
  }
  m.finish();
  return r;
}

OverrunSettings read_overrun(YamlMap m) {
  OverrunSettings o;
  o.max_consecutive = static_cast<int>(m.integer_or("max_consecutive", o.max_consecutive, 1, 1'000'000));
  o.window_ticks = static_cast<int>(m.integer_or("window_ticks", o.window_ticks, 1, 1024));
  o.max_in_window = static_cast<int>(m.integer_or("max_in_window", o.max_in_window, 1, o.window_ticks));
  m.finish();
  return o;
}

TelemetrySettings read_telemetry(YamlMap m) {
  TelemetrySettings t;
  t.csv_path = m.string_or("csv_path", "");
  t.ring_capacity_samples = static_cast<int>(m.integer_or("ring_capacity_samples", t.ring_capacity_samples, 64, 1 << 20));
  m.finish();
  return t;
}

SimBackendSettings read_sim(YamlMap m) {
  SimBackendSettings s;
  s.delay_ticks = static_cast<int>(m.integer_or("delay_ticks", s.delay_ticks, 0, LockstepPlant::kMaxDelayTicks));
  s.plant_substeps = static_cast<int>(m.integer_or("plant_substeps", s.plant_substeps, 1, 1000));
  m.finish();
  return s;
}

}  // namespace

std::size_t DaemonConfig::total_ticks() const { return run_ticks(to_sim_run(*this)); }

DaemonConfig load_daemon_config(const std::string& path) {
  YamlMap root = load_yaml_file(path);
  DaemonConfig c;
  c.path = path;
  root.ignore("anchors");
  c.controller = read_controller_mode(root, "controller");
  c.control_period_s = root.number("control_period_s", {1e-4, 0.1});
  c.hold_s = root.number_or("hold_s", 0.0, {0.0, 1e6});
  if (root.has("realtime")) c.realtime = read_realtime(root.map("realtime"));
  if (root.has("overrun")) c.overrun = read_overrun(root.map("overrun"));
  if (root.has("telemetry")) c.telemetry = read_telemetry(root.map("telemetry"));
  root.choice("backend", {"sim"});
  c.backend = Backend::sim;
  if (root.has("sim")) c.sim = read_sim(root.map("sim"));

  YamlList joints = root.list("joints");
  if (joints.size() == 0 || joints.size() > kMaxJoints)
    joints.fail("expected 1 to " + std::to_string(kMaxJoints) + " joints, got " + std::to_string(joints.size()));
  std::set<std::string> names;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    YamlMap j = joints.map(i);
    DaemonJoint joint;
    joint.name = j.string_or("name", "joint" + std::to_string(i));
    if (!names.insert(joint.name).second) j.fail("name", "duplicate joint name '" + joint.name + "'");
    joint.model = read_pendulum(j.map("model"));
    joint.gains = read_gains(j.map("gains"));
    joint.trajectory = read_trajectory(j.map("trajectory"), c.control_period_s);
    joint.plant = read_pendulum(j.map("plant"));
    j.finish();
    c.joints.push_back(joint);
  }
  root.finish();
  return c;
}

SimRun to_sim_run(const DaemonConfig& config) {
  SimRun run;
  run.scenario = std::filesystem::path(config.path).stem().string();
  run.title = "jointd " + config.path + " on the offline simulator";
  run.controller = config.controller;
  run.control_period_s = config.control_period_s;
  run.delay_ticks = config.sim.delay_ticks;
  run.plant_substeps = config.sim.plant_substeps;
  run.hold_s = config.hold_s;
  for (const DaemonJoint& j : config.joints) run.joints.push_back({j.plant, j.model, j.gains, j.trajectory});
  return run;
}

bool is_daemon_config(const std::string& path) { return load_yaml_file(path).has("backend"); }

}  // namespace jointd
