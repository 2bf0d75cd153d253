#include "config/simulation_config.hpp"

#include <filesystem>
#include <optional>
#include <set>

#include "config/adaptation_config.hpp"
#include "config/arm_config.hpp"
#include "config/arm_trajectory_config.hpp"
#include "config/config_kind.hpp"
#include "config/daemon_config.hpp"
#include "config/joint_config.hpp"
#include "config/yaml_reader.hpp"
#include "model/command_delay.hpp"
#include "model/joint_array.hpp"

namespace jointd {

namespace {

std::vector<SimRun> read_scenario(YamlMap& s) {
  SimRun base;
  base.scenario = s.string("name");
  base.title = s.string_or("title", base.scenario);
  base.control_period_s = s.number_or("control_period_s", 0.001, {1e-5, 0.1});
  base.delay_ticks = static_cast<int>(s.integer_or("delay_ticks", 0, 0, kMaxDelayTicks));
  base.plant_substeps = static_cast<int>(s.integer_or("plant_substeps", 10, 1, 1000));
  base.compensation = read_compensation(s, base.delay_ticks);

  const std::optional<ArmConfig> arm = read_arm(s);
  YamlList joints = s.list("joints");
  if (joints.size() == 0 || joints.size() > kMaxJoints)
    joints.fail("expected 1 to " + std::to_string(kMaxJoints) + " joints, got " + std::to_string(joints.size()));
  const bool arm_trajectory = has_arm_trajectory(s);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    YamlMap j = joints.map(i);
    const UrdfJoint* arm_joint = nullptr;
    if (arm) {
      // With arm: a joint is the URDF's of that name (no name without arm: each is its own pendulum).
      check_arm_joint(j, i, j.string("name"), *arm);
      arm_joint = &arm->model->joints()[i];
    }
    if (arm_trajectory && j.has("trajectory"))
      j.fail("trajectory", std::string("the arm's trajectory is the scenario's ") +
                               (s.has("arm_moves") ? "arm_moves" : "waypoints") +
                               "; allowed: a joint's own trajectory, or arm_moves or waypoints for all");
    const CommonJoint joint = read_common_joint(j, i,
                                                {.control_period_s = base.control_period_s,
                                                 .compensation = base.compensation,
                                                 .has_trajectory = !arm_trajectory,
                                                 .has_plant = true,
                                                 .arm_joint = arm_joint});
    j.finish();
    base.joints.push_back({joint.plant, joint.model, joint.gains, joint.trajectory, joint.limits, joint.feasibility});
  }
  std::vector<std::string> joint_names;  // a scenario's joints are named by their place (a name is for arm:)
  for (std::size_t j = 0; j < base.joints.size(); ++j) joint_names.push_back("joints[" + std::to_string(j) + "]");
  read_arm_joints(s, arm ? &*arm : nullptr, joint_names, base.joints, base.control_period_s, base.compensation);
  if (arm) {
    if (!arm->pendulum_controller) base.arm_model = arm->model;
    base.arm_plant = arm->plant;
  }
  check_run_size(run_ticks(base), base.joints.size(), base.control_period_s, s, "joints");

  std::vector<PendulumParams> models;
  for (const SimJoint& j : base.joints) models.push_back(j.model);
  read_adaptation_and_learning(s, models, base.control_period_s, base.adaptation, base.learning);

  YamlList controllers = s.list("controllers");
  if (controllers.size() == 0) controllers.fail("list at least one controller");
  std::vector<SimRun> runs;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    SimRun run = base;
    run.controller = *controller_mode_from_string(controllers.choice(i, controller_mode_names()));
    if (run.controller == ControllerMode::feedback && (run.adaptation.enabled || run.learning.enabled()))
      controllers.fail(kAdaptationNeedsFeedforward);
    runs.push_back(run);
  }
  s.finish();
  return runs;
}

}  // namespace

std::vector<SimRun> load_simulation_config(const std::string& path) {
  if (config_kind(path) == ConfigKind::jointd) {
    const DaemonConfig daemon = load_daemon_config(path);
    if (daemon.mode == DaemonMode::service)
      load_yaml_file(path).fail("mode",
                                "this is a jointd service config: its moves come as commands over the control "
                                "socket, so it has no trajectory to simulate; allowed: run it with jointd "
                                "--config, or give jointsim a oneshot jointd config or a simulation config "
                                "(config/sim.yaml, config/paper.yaml)");
    return {to_sim_run(daemon)};
  }
  expect_config_kind(path, ConfigKind::simulation);  // a report or simdrive config says so
  YamlMap root = load_yaml_file(path);
  root.ignore("anchors");  // holds the YAML anchors the scenarios refer to
  YamlList scenarios = root.list("scenarios");
  if (scenarios.size() == 0) scenarios.fail("list at least one scenario");
  std::vector<SimRun> runs;
  std::set<std::string> names;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    YamlMap s = scenarios.map(i);
    for (SimRun& r : read_scenario(s)) runs.push_back(std::move(r));
    if (!names.insert(runs.back().scenario).second)
      s.fail("name", "duplicate scenario name '" + runs.back().scenario + "'");
  }
  root.finish();
  return runs;
}

SimRun to_sim_run(const DaemonConfig& config) {
  SimRun run;
  run.scenario = std::filesystem::path(config.path).stem().string();
  run.title = "jointd " + config.path + " on the offline simulator";
  run.controller = config.controller;
  run.control_period_s = config.control_period_s;
  const bool can = config.backend == Backend::can;
  run.delay_ticks = config.command_delay_ticks();
  run.plant_substeps = config.sim.plant_substeps;
  run.hold_s = config.hold_s;
  run.compensation = config.compensation;
  run.adaptation = config.adaptation;
  run.learning = config.learning;
  run.faults = config.faults;
  run.on_complete = config.on_complete;
  for (const DaemonJoint& j : config.joints)
    run.joints.push_back({can ? j.model : j.plant, j.model, j.gains, j.trajectory, j.limits, j.feasibility});
  run.arm_model = config.arm_model;
  run.arm_plant = can ? config.arm_model : config.arm_plant;
  return run;
}

}  // namespace jointd
