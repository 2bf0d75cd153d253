#include "config/simulation_config.hpp"

#include <set>

#include "config/adaptation_config.hpp"
#include "config/daemon_config.hpp"
#include "config/joint_config.hpp"
#include "config/yaml_reader.hpp"
#include "model/joint_array.hpp"
#include "model/lockstep_plant.hpp"

namespace jointd {

namespace {

std::vector<SimRun> read_scenario(YamlMap& s) {
  SimRun base;
  base.scenario = s.string("name");
  base.title = s.string_or("title", base.scenario);
  base.control_period_s = s.number_or("control_period_s", 0.001, {1e-5, 0.1});
  base.delay_ticks = static_cast<int>(s.integer_or("delay_ticks", 0, 0, LockstepPlant::kMaxDelayTicks));
  base.plant_substeps = static_cast<int>(s.integer_or("plant_substeps", 10, 1, 1000));
  if (s.has("compensation")) {
    YamlMap c = s.map("compensation");
    base.compensation.enabled = true;
    base.compensation.delay_ticks =
        static_cast<int>(c.integer_or("delay_ticks", base.delay_ticks, 0, Controller::kMaxDelayTicks));
    c.finish();
  }

  YamlList joints = s.list("joints");
  if (joints.size() == 0 || joints.size() > kMaxJoints)
    joints.fail("expected 1 to " + std::to_string(kMaxJoints) + " joints, got " + std::to_string(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) {
    YamlMap j = joints.map(i);
    SimJoint joint;
    joint.plant = read_pendulum(j.map("plant"));
    joint.model = read_model(j, i);
    joint.gains = read_gains(j.map("gains"));
    joint.trajectory = read_trajectory(j.map("trajectory"), base.control_period_s);
    if (j.has("limits")) joint.limits = read_limits(j.map("limits"));
    joint.feasibility = check_joint_torque(j, joint.trajectory, joint.model, joint.limits, base.control_period_s,
                                           base.compensation);
    joint.trajectory = joint.feasibility.spec;
    j.finish();
    base.joints.push_back(joint);
  }
  check_run_size(base, s, "joints");

  if (s.has("adaptation")) {
    base.adaptation = read_adaptation(s.map("adaptation"));
    for (std::size_t i = 0; i < base.joints.size(); ++i)
      if (base.adaptation.enabled && !within_bounds(base.adaptation, base.joints[i].model))
        s.fail("adaptation", "joints[" + std::to_string(i) + "].model must lie within the adaptation's bounds");
  }
  if (s.has("learning")) base.learning = read_learning(s.map("learning"), base.control_period_s);
  if (base.adaptation.enabled && base.learning.enabled())
    s.fail("learning", "adaptation and learning are exclusive: enable one of them");

  YamlList controllers = s.list("controllers");
  if (controllers.size() == 0) controllers.fail("list at least one controller");
  std::vector<SimRun> runs;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    SimRun run = base;
    run.controller = *controller_mode_from_string(controllers.choice(i, controller_mode_names()));
    if (run.controller == ControllerMode::feedback && (run.adaptation.enabled || run.learning.enabled()))
      controllers.fail("adaptation and learning act on the feedforward: feedback alone has none");
    runs.push_back(run);
  }
  s.finish();
  return runs;
}

}  // namespace

std::vector<SimRun> load_simulation_config(const std::string& path) {
  if (is_daemon_config(path)) return {to_sim_run(load_daemon_config(path))};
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

}  // namespace jointd
