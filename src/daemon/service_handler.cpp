#include "daemon/service_handler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "control/arm_path_check.hpp"
#include "control/torque_feasibility.hpp"
#include "daemon/drive_report.hpp"
#include "daemon/loop_config.hpp"
#include "daemon/loop_summary.hpp"
#include "trajectory/arm_trajectory.hpp"

namespace jointd {

namespace {

using service::ErrorCode;
using service::ProtocolError;

// After each move, the loop holds its table's last sample: give the smoothing filter time to
// bring it to rest (30 Hz: time constant 5 ms).
constexpr double kSettleS = 0.1;

// A trajectory command's first waypoint is where the arm is: its θ_d, to within this. The path
// then starts from θ_d exactly (a planner's start state is the measured position, which the
// feedback keeps within the following error of θ_d; this is well inside every such limit).
constexpr double kPathStartToleranceRad = 0.01;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

ServiceHandler::ServiceHandler(const DaemonConfig& config, ControlLoop& loop, std::string sched_policy)
    : config_(config), loop_(loop), sched_policy_(std::move(sched_policy)), learning_(config) {
  for (const DaemonJoint& j : config.joints) names_.push_back(j.name);
}

std::vector<double> ServiceHandler::desired_rad(const LoopSnapshot& now) const {
  std::vector<double> d;
  for (std::size_t j = 0; j < config_.joints.size(); ++j) d.push_back(now.joints[j].desired_rad);
  return d;
}

std::optional<LoopOutcome> ServiceHandler::fault(const LoopSnapshot& now) const {
  if (faulted_) return faulted_;
  // Detected by the loop and not yet handed to the daemon's main thread (a controlled stop under
  // way, or halted within the last supervision period), at its own tick. A fault from before the
  // last reset is still in the snapshot until the loop's first tick after it: it is reset. SIGTERM's
  // stop is not a fault to reset.
  const std::optional<FaultKind> kind = decode_optional<FaultKind>(now.fault);
  if (!kind || now.fault_tick < run_start_tick_ || *kind == FaultKind::stop_requested) return std::nullopt;
  return LoopOutcome{DetectedFault{*kind, now.fault_joint, now.fault_tick, config_.faults.reaction(*kind)}};
}

DaemonState ServiceHandler::state(const LoopSnapshot& now) const {
  DaemonFacts f;
  f.supervisor = supervisor_;
  f.mode = now.mode;
  f.fault = fault(now).has_value();
  f.reset_asked = resetting_;
  // Reset and resumed: the snapshot shows the halt (and its fault) until the loop's first tick.
  f.resumed = !faulted_ && run_start_tick_ > 0 && now.cycles <= run_start_tick_;
  f.stop_pending = stop_id_ > now.plan_id;
  f.move = current(now) != nullptr;
  return daemon_state(f);
}

DaemonState ServiceHandler::state() {
  const std::lock_guard lock(mutex_);
  return state(loop_.snapshot());
}

void ServiceHandler::prune(const LoopSnapshot& now) {
  while (!offered_.empty() && offered_.front().id < now.plan_id) offered_.pop_front();
}

const ServiceHandler::Move* ServiceHandler::current_offered(const LoopSnapshot& now) const {
  for (const Move& m : offered_) {
    if (m.id > now.plan_id) return &m;  // offered, not taken yet: the loop takes it next
    if (m.id == now.plan_id && follows_table(now.mode) && now.plan_sample < now.plan_samples) return &m;
  }
  return nullptr;
}

const ServiceHandler::Move* ServiceHandler::current(const LoopSnapshot& now) const {
  if (const Move* m = current_offered(now)) return m;
  return waiting_.empty() ? nullptr : &waiting_.front();  // accepted, offered at the next pump()
}

std::size_t ServiceHandler::queued(const LoopSnapshot& now) const {
  const Move* c = current_offered(now);
  if (!c) return waiting_.empty() ? 0 : waiting_.size() - 1;
  std::size_t n = waiting_.size();
  for (const Move& m : offered_) n += m.id > c->id;
  return n;
}

bool ServiceHandler::waits_for_learning(const std::string& trajectory) const {
  // A repetition's correction is learned from the run of its trajectory before it: it waits for
  // that run's end (and not for the runs of other trajectories).
  return !trajectory.empty() && learning_.enabled() && learning_.awaiting(trajectory);
}

std::variant<std::unique_ptr<LoopPlan>, ProtocolError> ServiceHandler::plan(const Move& move,
                                                                            const std::vector<double>& from_rad) const {
  const double period_s = config_.control_period_s;
  // Each joint starts where its θ_d is: no step. Joints the move does not name hold there.
  std::vector<TrajectorySpec> specs;
  for (std::size_t j = 0; j < config_.joints.size(); ++j) specs.push_back(hold_at(from_rad.at(j)));
  auto add = [&](std::size_t joint, MoveSpec m) { specs[joint].moves.push_back(m); };
  if (!move.path.waypoints.empty()) {
    auto path = plan_path(move.path, from_rad);
    if (auto* e = std::get_if<ProtocolError>(&path)) return *e;
    auto result = std::make_unique<LoopPlan>();
    result->id = move.id;
    const auto& path_specs = std::get<std::vector<TrajectorySpec>>(path);
    result->tables = make_joint_tables(config_, [&](std::size_t j) { return path_specs[j]; });
    return result;
  }
  if (!move.trajectory.empty()) {
    const NamedTrajectory* named = config_.service.find_trajectory(move.trajectory);
    if (!named) return ProtocolError{ErrorCode::rejected, "no trajectory '" + move.trajectory + "' in " + config_.path};
    for (const NamedTrajectoryJoint& nj : named->joints) {
      specs[nj.joint].moves.clear();
      for (const MoveSpec& m : nj.moves) add(nj.joint, m);
      specs[nj.joint].moves.back().dwell_s = std::max(specs[nj.joint].moves.back().dwell_s, kSettleS);
    }
  } else {
    for (std::size_t i = 0; i < move.command.joints.size(); ++i) {
      const service::JointMove& jm = move.command.joints[i];
      if (jm.joint >= config_.joints.size())
        return ProtocolError{ErrorCode::rejected, "joints[" + std::to_string(i) + "].joint is " +
                                                      std::to_string(jm.joint) + "; allowed: 0 to " +
                                                      std::to_string(config_.joints.size() - 1)};
      specs[jm.joint].moves.clear();
      add(jm.joint, MoveSpec{jm.target_rad, jm.duration_s, 0.0, kSettleS});
    }
  }
  auto result = std::make_unique<LoopPlan>();
  result->id = move.id;
  for (std::size_t j = 0; j < specs.size(); ++j) {
    const DaemonJoint& joint = config_.joints[j];
    const JointLimits& l = joint.limits;
    for (const MoveSpec& m : specs[j].moves)
      if (m.target_rad < l.min_position_rad || m.target_rad > l.max_position_rad)
        return ProtocolError{ErrorCode::rejected, "joint " + joint.name + ": target_rad " + number(m.target_rad) +
                                                      " is outside its soft limits; allowed: [" +
                                                      number(l.min_position_rad) + ", " + number(l.max_position_rad) +
                                                      "]"};
    if (config_.arm_model) continue;  // the whole arm's torque: from the tables, below
    const TorqueFeasibility f = check_torque_feasibility(specs[j], joint.model, l, period_s, config_.compensation);
    if (f.verdict != TorqueVerdict::fits)
      return ProtocolError{ErrorCode::rejected, "joint " + joint.name + ": the move needs " + number(f.needed_nm) +
                                                    " N·m but limits.max_torque_nm allows " + number(f.allowed_nm) +
                                                    "; allowed: a longer duration_s"};
  }
  result->tables = make_joint_tables(config_, [&](std::size_t j) { return specs[j]; });
  for (std::size_t j = 0; j < specs.size() && config_.arm_model; ++j) {
    const double needed_nm = result->tables[j].peak_feedforward_nm();
    if (needed_nm > config_.joints[j].limits.max_torque_nm)
      return ProtocolError{ErrorCode::rejected,
                           "joint " + config_.joints[j].name + ": the move needs " + number(needed_nm) +
                               " N·m (the arm's inverse dynamics) but " + "limits.max_torque_nm allows " +
                               number(config_.joints[j].limits.max_torque_nm) + "; allowed: a longer duration_s"};
  }
  return result;
}

std::variant<std::vector<TrajectorySpec>, ProtocolError> ServiceHandler::plan_path(
    const service::TrajectoryCommand& path, const std::vector<double>& from_rad) const {
  // The request's joints, as indices of the config's; the others hold where they are.
  std::vector<std::size_t> named;
  if (path.joint_names.empty()) {
    for (std::size_t j = 0; j < config_.joints.size(); ++j) named.push_back(j);
  } else {
    for (std::size_t i = 0; i < path.joint_names.size(); ++i) {
      const auto it = std::find(names_.begin(), names_.end(), path.joint_names[i]);
      if (it == names_.end()) {
        std::string all;
        for (const std::string& n : names_) all += (all.empty() ? "" : ", ") + n;
        return ProtocolError{ErrorCode::rejected, "joint_names[" + std::to_string(i) + "] '" + path.joint_names[i] +
                                                      "' is not a joint of " + config_.path + "; allowed: " + all};
      }
      named.push_back(static_cast<std::size_t>(it - names_.begin()));
    }
  }
  std::vector<Waypoint> waypoints;
  for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
    const Waypoint& w = path.waypoints[i];
    const std::string where = "waypoint " + std::to_string(i) + " (t_s " + number(w.t_s) + "): ";
    if (w.positions_rad.size() != named.size() ||
        (!w.velocities_rad_s.empty() && w.velocities_rad_s.size() != named.size()))
      return ProtocolError{ErrorCode::bad_field, where + std::to_string(w.positions_rad.size()) +
                                                     " positions_rad and " + std::to_string(w.velocities_rad_s.size()) +
                                                     " velocities_rad_s; allowed: " + std::to_string(named.size()) +
                                                     " of each (one per joint of joint_names), velocities optional"};
    Waypoint full{w.t_s, from_rad, {}};
    if (!w.velocities_rad_s.empty()) full.velocities_rad_s.assign(from_rad.size(), 0.0);
    for (std::size_t k = 0; k < named.size(); ++k) {
      full.positions_rad[named[k]] = w.positions_rad[k];
      if (!w.velocities_rad_s.empty()) full.velocities_rad_s[named[k]] = w.velocities_rad_s[k];
    }
    waypoints.push_back(std::move(full));
  }
  // The path starts where θ_d is: no step.
  for (std::size_t k = 0; k < named.size(); ++k) {
    const std::size_t j = named[k];
    const double start = waypoints.front().positions_rad[j];
    if (std::abs(start - from_rad[j]) > kPathStartToleranceRad)
      return ProtocolError{ErrorCode::rejected, "waypoint 0 (t_s " + number(waypoints.front().t_s) + "): joint " +
                                                    names_[j] + ": positions_rad[" + std::to_string(k) + "] " +
                                                    number(start) + " is not where the joint is (θ_d " +
                                                    number(from_rad[j]) + "); allowed: within " +
                                                    number(kPathStartToleranceRad) + " rad of it"};
    waypoints.front().positions_rad[j] = from_rad[j];
  }
  std::vector<ArmPathJoint> joints;
  for (const DaemonJoint& j : config_.joints) joints.push_back({j.name, j.limits});
  const std::unique_ptr<ArmDynamics> arm = config_.controller_dynamics();
  if (const auto e = check_waypoints(waypoints, joints, *arm, config_.control_period_s))
    return ProtocolError{ErrorCode::rejected, e->message};
  return waypoint_trajectories(waypoints, joints.size());
}

std::optional<ProtocolError> ServiceHandler::offer(Move& move, std::unique_ptr<LoopPlan> p) {
  if (!move.trajectory.empty()) learning_.prepare(move.trajectory, *p);
  if (!loop_.offer(p)) return ProtocolError{ErrorCode::busy, "the loop's queue of moves is full; retry"};
  learning_.offered(move.id);
  offered_.push_back(std::move(move));
  return std::nullopt;
}

void ServiceHandler::offer_waiting(const LoopSnapshot& now) {
  while (!waiting_.empty() && !waits_for_learning(waiting_.front().trajectory)) {
    Move next = waiting_.front();
    // Planned again, from where it starts, now that the repetition before it has been learned from.
    const std::vector<double> from = current_offered(now) ? offered_.back().end_rad : desired_rad(now);
    auto planned = plan(next, from);
    std::optional<ProtocolError> refusal;
    if (auto* e = std::get_if<ProtocolError>(&planned))
      refusal = *e;
    else
      refusal = offer(next, std::move(std::get<std::unique_ptr<LoopPlan>>(planned)));
    if (refusal && refusal->code == ErrorCode::busy) return;  // the loop's queue: the next pump
    waiting_.pop_front();
    if (!refusal) continue;
    // The client was told `queued: true`: say why it did not run, and drop the moves behind it,
    // which were checked from its end.
    spdlog::error("queued move {} refused when its turn came: {}; {} move(s) behind it dropped", next.id,
                  refusal->message, waiting_.size());
    refused_ = std::make_pair(next.id, refusal->message);
    waiting_.clear();
  }
}

namespace {

// Where each table ends, and how long the longest lasts.
void record_plan(const LoopPlan& p, double period_s, std::vector<double>& end_rad, double& duration_s) {
  std::size_t samples = 0;
  end_rad.clear();
  for (const TrajectoryTable& t : p.tables) {
    samples = std::max(samples, t.size());
    end_rad.push_back(t.at(t.size() - 1).position_rad);
  }
  duration_s = static_cast<double>(samples) * period_s;
}

}  // namespace

service::CommandResult ServiceHandler::status() {
  const std::lock_guard lock(mutex_);
  const LoopSnapshot now = loop_.snapshot();
  prune(now);
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t j = 0; j < config_.joints.size(); ++j)
    joints.push_back({{"name", names_[j]},
                      {"position_rad", now.joints[j].position_rad},
                      {"velocity_rad_s", now.joints[j].velocity_rad_s},
                      {"torque_nm", now.joints[j].torque_nm},
                      {"desired_rad", now.joints[j].desired_rad}});
  const DaemonState s = state(now);
  const std::optional<LoopOutcome> f = fault(now);
  nlohmann::json fault_json = nullptr;
  if (f && f->fault) {
    fault_json = {{"kind", std::string(jointd::to_string(f->fault->kind))},
                  {"joint", names_.at(f->fault->joint)},
                  {"tick", f->fault->tick},
                  {"message", describe(*f, names_)}};
    if (reset_failure_) fault_json["reset_failed"] = *reset_failure_;
  }
  nlohmann::json move = nullptr;
  if (const Move* m = s == DaemonState::moving ? current(now) : nullptr) {
    // Offered but not yet taken (the loop takes it at a tick boundary, after its ramp-in): 0 s in.
    const double elapsed_s =
        now.plan_id == m->id ? static_cast<double>(now.plan_sample) * config_.control_period_s : 0.0;
    move = {{"move_id", m->id},
            {"elapsed_s", elapsed_s},
            {"duration_s", m->duration_s},
            {"progress", 100.0 * std::min(1.0, elapsed_s / m->duration_s)},
            {"queued", queued(now)}};
    if (!m->trajectory.empty()) move["trajectory"] = m->trajectory;
  }
  nlohmann::json refused = nullptr;
  if (refused_) refused = {{"move_id", refused_->first}, {"message", refused_->second}};
  return nlohmann::json{
      {"state", std::string(jointd::to_string(s))},
      {"fault", fault_json},
      {"joints", joints},
      {"move", move},
      {"refused", refused},
      {"learning", learning_.status()},
      {"drives", drives_json(config_, {now.drives.data(), config_.joints.size()}, MonotonicClock::now())},
      {"loop",
       {{"cycles", now.cycles},
        {"overruns", now.overruns},
        {"missed_periods", now.missed_periods},
        {"running", now.mode != ArmMode::halted}}}};
}

service::CommandResult ServiceHandler::move(const service::MoveCommand& command) {
  return submit(Move{0, command.trajectory, command, {}, {}, 0.0});
}

service::CommandResult ServiceHandler::trajectory(const service::TrajectoryCommand& trajectory) {
  return submit(Move{0, {}, {}, trajectory, {}, 0.0});
}

service::CommandResult ServiceHandler::submit(Move m) {
  const std::lock_guard lock(mutex_);
  const LoopSnapshot now = loop_.snapshot();
  prune(now);
  const DaemonState s = state(now);
  if (s == DaemonState::starting)
    return ProtocolError{ErrorCode::busy, "jointd is starting; retry once the state is holding"};
  if (s == DaemonState::faulted)
    return ProtocolError{ErrorCode::not_permitted,
                         "faulted: " + describe(*fault(now), names_) + "; send fault-reset first"};
  if (s == DaemonState::resetting)
    return ProtocolError{ErrorCode::busy, "a fault reset is under way; retry once the state is holding"};
  if (s == DaemonState::stopping)
    return ProtocolError{ErrorCode::busy, "a stop is under way; retry once the state is holding"};
  const bool busy = s == DaemonState::moving || !waiting_.empty();
  const Move* c = current(now);
  if (busy && config_.service.move_while_moving == MoveWhileMoving::refuse)
    return ProtocolError{ErrorCode::busy, "a move is under way (move_id " + std::to_string(c ? c->id : 0) +
                                              "); service.move_while_moving is refuse"};
  if (busy && queued(now) >= config_.service.max_queued_moves)
    return ProtocolError{ErrorCode::busy,
                         "the queue is full (" + std::to_string(queued(now)) + " moves; service.max_queued_moves)"};
  m.id = next_id_;
  // Planned from where it will start: θ_d now, or where the move before it in line ends.
  const std::vector<double> from = !busy               ? desired_rad(now)
                                   : !waiting_.empty() ? waiting_.back().end_rad
                                                       : offered_.back().end_rad;
  auto planned = plan(m, from);
  if (auto* e = std::get_if<ProtocolError>(&planned)) {
    if (busy)
      e->message += " (from " + number(from.at(0)) + (from.size() > 1 ? " rad, ..." : " rad") +
                    ", where the move before it ends)";
    return *e;
  }
  std::unique_ptr<LoopPlan>& p = std::get<std::unique_ptr<LoopPlan>>(planned);
  record_plan(*p, config_.control_period_s, m.end_rad, m.duration_s);
  const nlohmann::json reply{{"move_id", m.id}, {"queued", busy}, {"duration_s", m.duration_s}};
  if (!waiting_.empty() || waits_for_learning(m.trajectory)) {
    waiting_.push_back(std::move(m));
  } else if (auto e = offer(m, std::move(p))) {
    return *e;
  }
  ++next_id_;
  return reply;
}

service::CommandResult ServiceHandler::stop() {
  const std::lock_guard lock(mutex_);
  const DaemonState s = state(loop_.snapshot());
  if (s == DaemonState::faulted)
    return ProtocolError{ErrorCode::not_permitted, "faulted: the drives are already stopped"};
  if (s == DaemonState::resetting)
    return ProtocolError{ErrorCode::not_permitted, "a fault reset is under way: the drives are not moving"};
  // The loop drops the moves queued before it and decelerates from where its desired trajectory
  // is at its next tick (after taking a move offered just before, if any): no step, and from the
  // state it really has.
  waiting_.clear();
  offered_.clear();
  stop_id_ = next_id_++;
  loop_.stop_motion(stop_id_);
  return nlohmann::json{{"state", std::string(jointd::to_string(DaemonState::stopping))}};
}

service::CommandResult ServiceHandler::estop() {
  const std::lock_guard lock(mutex_);
  waiting_.clear();
  offered_.clear();
  if (resetting_) {
    // A reset not taken yet is called off; one under way is followed by the estop, at the loop's
    // first tick (set_running()).
    estop_during_reset_ = !std::exchange(reset_requested_, false);
    resetting_ = false;
  }
  if (!faulted_) {
    loop_.emergency_stop();
    // Faulted from now on for the commands, even before the loop has halted (set_faulted() then
    // records its outcome): a fault-reset may follow at once.
    faulted_ = LoopOutcome{DetectedFault{FaultKind::emergency_stop, 0, loop_.cycles(),
                                         config_.faults.reaction(FaultKind::emergency_stop)}};
  }
  return nlohmann::json{
      {"state", std::string(jointd::to_string(DaemonState::faulted))},
      {"reaction", std::string(jointd::to_string(config_.faults.reaction(FaultKind::emergency_stop)))}};
}

service::CommandResult ServiceHandler::fault_reset() {
  const std::lock_guard lock(mutex_);
  const LoopSnapshot now = loop_.snapshot();
  if (state(now) == DaemonState::resetting)
    return ProtocolError{ErrorCode::not_permitted, "a fault reset is already under way; status shows when it is done"};
  // A fault the loop has detected counts even before the main thread has taken it over: it
  // resets once the drives are halted (take_fault_reset() is read only then).
  if (!fault(now)) return ProtocolError{ErrorCode::not_permitted, "there is no fault to reset"};
  reset_requested_ = true;
  resetting_ = true;
  reset_failure_.reset();
  return nlohmann::json{{"state", std::string(jointd::to_string(DaemonState::resetting))}};
}

service::CommandResult ServiceHandler::stats() {
  const std::lock_guard lock(mutex_);
  const std::optional<LoopOutcome> f = fault(loop_.snapshot());
  // Every tick so far, whole: the counters and distributions agree with each other.
  nlohmann::json j = loop_.read_stats([&](const LoopStats& st) {
    return summary_to_json(LoopSummary{f.value_or(LoopOutcome{}), config_.controller, sched_policy_, names_, &st});
  });
  // The run is not over: "completed" would be wrong.
  j["end"] = f ? "faulted: " + describe(*f, names_) : std::string("running");
  return j;
}

void ServiceHandler::pump() {
  std::optional<ServiceLearning::Lesson> lesson;
  {
    const std::lock_guard lock(mutex_);
    if (faulted_ || resetting_) return;
    lesson = learning_.take_lesson(loop_.snapshot());
  }
  // Off the mutex: the commands are answered while a repetition is learned from (a move of a
  // named trajectory meanwhile waits for it, in waiting_).
  if (lesson) lesson->learn();
  const std::lock_guard lock(mutex_);
  if (lesson) learning_.commit(std::move(*lesson));
  if (faulted_ || resetting_) return;
  const LoopSnapshot now = loop_.snapshot();
  prune(now);
  const DaemonState s = state(now);
  if (s == DaemonState::holding || s == DaemonState::moving) offer_waiting(now);
}

void ServiceHandler::set_faulted(const LoopOutcome& outcome) {
  const std::lock_guard lock(mutex_);
  faulted_ = outcome;
  waiting_.clear();
  offered_.clear();
  learning_.abandon();
}

void ServiceHandler::set_supervisor(SupervisorState state) {
  const std::lock_guard lock(mutex_);
  supervisor_ = state;
}

void ServiceHandler::set_running() {
  const std::lock_guard lock(mutex_);
  faulted_.reset();
  resetting_ = false;
  reset_requested_ = false;
  stop_id_ = 0;
  offered_.clear();
  waiting_.clear();
  run_start_tick_ = loop_.cycles();  // the loop does not run: its next tick is the new run's first
  if (std::exchange(estop_during_reset_, false)) {
    loop_.emergency_stop();
    faulted_ = LoopOutcome{DetectedFault{FaultKind::emergency_stop, 0, run_start_tick_,
                                         config_.faults.reaction(FaultKind::emergency_stop)}};
  }
}

void ServiceHandler::set_reset_failed(const std::string& reason) {
  const std::lock_guard lock(mutex_);
  resetting_ = false;
  reset_requested_ = false;
  estop_during_reset_ = false;
  reset_failure_ = reason;
}

bool ServiceHandler::take_fault_reset() {
  const std::lock_guard lock(mutex_);
  return std::exchange(reset_requested_, false);
}

}  // namespace jointd
