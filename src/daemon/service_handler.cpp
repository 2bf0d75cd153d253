#include "daemon/service_handler.hpp"

#include <algorithm>
#include <cstdio>

#include "control/torque_feasibility.hpp"
#include "loop/loop_summary.hpp"

namespace jointd {

namespace {

using service::ErrorCode;
using service::ProtocolError;

// After each move, the loop holds its table's last sample: give the smoothing filter time to
// bring it to rest (30 Hz: time constant 5 ms).
constexpr double kSettleS = 0.1;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

ServiceHandler::ServiceHandler(const DaemonConfig& config, ControlLoop& loop, const TelemetryWriter& telemetry,
                               std::string sched_policy)
    : config_(config), loop_(loop), telemetry_(telemetry), sched_policy_(std::move(sched_policy)) {
  for (const DaemonJoint& j : config.joints) names_.push_back(j.name);
}

TelemetrySample ServiceHandler::latest() const {
  if (const std::optional<TelemetrySample> s = telemetry_.latest()) return *s;
  TelemetrySample none{};  // before the first tick: the joints where the config starts them
  none.joint_count = static_cast<std::uint32_t>(config_.joints.size());
  return none;
}

bool ServiceHandler::moving(const TelemetrySample& now) const {
  return offered_id_ > now.plan_id || (now.plan_id > 0 && now.plan_sample < now.plan_samples);
}

std::variant<std::unique_ptr<LoopPlan>, ProtocolError> ServiceHandler::plan(const Move& move,
                                                                            const TelemetrySample& now) const {
  const double period_s = config_.control_period_s;
  // Each joint starts where its θ_d is: no step. Joints the move does not name hold there.
  std::vector<TrajectorySpec> specs;
  for (std::size_t j = 0; j < config_.joints.size(); ++j) specs.push_back(hold_at(now.joints[j].desired_rad));
  auto add = [&](std::size_t joint, MoveSpec m) { specs[joint].moves.push_back(m); };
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
        return ProtocolError{ErrorCode::rejected, "joints[" + std::to_string(i) + "].joint is " + std::to_string(jm.joint) +
                                                      "; allowed: 0 to " + std::to_string(config_.joints.size() - 1)};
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
                                                      number(l.min_position_rad) + ", " + number(l.max_position_rad) + "]"};
    const TorqueFeasibility f = check_torque_feasibility(specs[j], joint.model, l, period_s, config_.compensation);
    if (f.verdict != TorqueVerdict::fits)
      return ProtocolError{ErrorCode::rejected, "joint " + joint.name + ": the move needs " + number(f.needed_nm) +
                                                    " N·m but limits.max_torque_nm allows " + number(f.allowed_nm) +
                                                    "; allowed: a longer duration_s"};
    result->tables.emplace_back(specs[j], joint.model, period_s, config_.compensation);
  }
  return result;
}

std::unique_ptr<LoopPlan> ServiceHandler::hold_plan(const TelemetrySample& now) {
  auto p = std::make_unique<LoopPlan>();
  p->id = next_id_++;
  for (std::size_t j = 0; j < config_.joints.size(); ++j)
    p->tables.emplace_back(hold_at(now.joints[j].desired_rad), config_.joints[j].model, config_.control_period_s,
                           config_.compensation);
  return p;
}

std::optional<ProtocolError> ServiceHandler::start(Move& move, const TelemetrySample& now) {
  auto planned = plan(move, now);
  if (auto* e = std::get_if<ProtocolError>(&planned)) return *e;
  std::unique_ptr<LoopPlan>& p = std::get<std::unique_ptr<LoopPlan>>(planned);
  std::size_t samples = 0;
  for (const TrajectoryTable& t : p->tables) samples = std::max(samples, t.size());
  if (!loop_.offer(p)) return ProtocolError{ErrorCode::busy, "the loop has not taken the previous command yet; retry"};
  offered_id_ = move.id;
  offered_duration_s_ = static_cast<double>(samples) * config_.control_period_s;
  offered_trajectory_ = move.trajectory;
  return std::nullopt;
}

service::CommandResult ServiceHandler::status() {
  const std::lock_guard lock(mutex_);
  const TelemetrySample now = latest();
  const bool is_moving = moving(now);
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t j = 0; j < config_.joints.size(); ++j)
    joints.push_back({{"name", names_[j]},
                      {"position_rad", now.joints[j].position_rad},
                      {"velocity_rad_s", now.joints[j].velocity_rad_s},
                      {"torque_nm", now.joints[j].torque_nm}});
  nlohmann::json fault = nullptr;
  if (faulted_ && faulted_->fault)
    fault = {{"kind", std::string(to_string(faulted_->fault->kind))},
             {"joint", names_.at(faulted_->fault->joint)},
             {"message", describe(*faulted_, names_)}};
  nlohmann::json move = nullptr;
  if (!faulted_ && is_moving) {
    // Offered but not yet taken (the loop takes it at a tick boundary, after its ramp-in): 0 s in.
    const double elapsed_s =
        now.plan_id == offered_id_ ? static_cast<double>(now.plan_sample) * config_.control_period_s : 0.0;
    move = {{"move_id", offered_id_},
            {"elapsed_s", elapsed_s},
            {"duration_s", offered_duration_s_},
            {"progress", 100.0 * std::min(1.0, elapsed_s / offered_duration_s_)},
            {"queued", queue_.size()}};
    if (!offered_trajectory_.empty()) move["trajectory"] = offered_trajectory_;
  }
  const std::string state = faulted_ ? "faulted" : now.stopping ? "stopping" : is_moving ? "moving" : "holding";
  return nlohmann::json{{"state", state},
                        {"fault", fault},
                        {"joints", joints},
                        {"move", move},
                        {"loop", {{"cycles", loop_.cycles()}, {"overruns", loop_.overruns()},
                                  {"missed_periods", loop_.stats().missed_periods}}}};
}

service::CommandResult ServiceHandler::move(const service::MoveCommand& command) {
  const std::lock_guard lock(mutex_);
  if (faulted_) return ProtocolError{ErrorCode::not_permitted, "faulted: " + describe(*faulted_, names_) + "; send fault-reset first"};
  const TelemetrySample now = latest();
  Move m{next_id_, command.trajectory, command};
  // Validate now, whether it starts now or later: a queued move must not fail when its turn comes.
  if (auto planned = plan(m, now); std::holds_alternative<ProtocolError>(planned))
    return std::get<ProtocolError>(planned);
  const bool busy = moving(now) || !queue_.empty();
  if (busy && config_.service.move_while_moving == MoveWhileMoving::refuse)
    return ProtocolError{ErrorCode::busy, "a move is under way (move_id " + std::to_string(offered_id_) +
                                              "); service.move_while_moving is refuse"};
  if (busy && queue_.size() >= config_.service.max_queued_moves)
    return ProtocolError{ErrorCode::busy, "the queue is full (" + std::to_string(queue_.size()) +
                                              " moves; service.max_queued_moves)"};
  ++next_id_;
  if (busy) {
    queue_.push_back(m);
    return nlohmann::json{{"move_id", m.id}, {"queued", true}, {"duration_s", nullptr}};
  }
  if (auto e = start(m, now)) return *e;
  return nlohmann::json{{"move_id", m.id}, {"queued", false}, {"duration_s", offered_duration_s_}};
}

service::CommandResult ServiceHandler::stop() {
  const std::lock_guard lock(mutex_);
  if (faulted_) return ProtocolError{ErrorCode::not_permitted, "faulted: the drives are already stopped"};
  queue_.clear();
  std::unique_ptr<LoopPlan> hold = hold_plan(latest());
  const std::uint64_t id = hold->id;
  if (!loop_.offer(hold)) return ProtocolError{ErrorCode::busy, "the loop has not taken the previous command yet; retry"};
  offered_id_ = id;
  offered_duration_s_ = 0.0;
  offered_trajectory_.clear();
  return nlohmann::json{{"state", "stopping"}};
}

service::CommandResult ServiceHandler::estop() {
  const std::lock_guard lock(mutex_);
  queue_.clear();
  if (!faulted_) {
    loop_.emergency_stop();
    // Faulted from now on for the commands, even before the loop has halted (set_faulted() then
    // records its outcome): a fault-reset may follow at once.
    faulted_ = LoopOutcome{DetectedFault{FaultKind::emergency_stop, 0, loop_.cycles(),
                                         config_.faults.reaction(FaultKind::emergency_stop)}};
  }
  return nlohmann::json{{"state", "faulted"},
                        {"reaction", std::string(to_string(config_.faults.reaction(FaultKind::emergency_stop)))}};
}

service::CommandResult ServiceHandler::fault_reset() {
  const std::lock_guard lock(mutex_);
  if (!faulted_) return ProtocolError{ErrorCode::not_permitted, "there is no fault to reset"};
  reset_requested_ = true;
  return nlohmann::json{{"state", "holding"}};
}

service::CommandResult ServiceHandler::stats() {
  const std::lock_guard lock(mutex_);
  // Read while the loop runs: each counter is whole, the set is not one tick's.
  const LoopSummary summary{faulted_.value_or(LoopOutcome{}), config_.controller, sched_policy_, names_, &loop_.stats()};
  return summary_to_json(summary);
}

void ServiceHandler::pump() {
  const std::lock_guard lock(mutex_);
  if (faulted_ || queue_.empty()) return;
  const TelemetrySample now = latest();
  if (moving(now)) return;
  Move next = queue_.front();
  queue_.pop_front();
  start(next, now);  // validated when queued; a refusal here (the loop busy) cannot happen: it is idle
}

void ServiceHandler::set_faulted(const LoopOutcome& outcome) {
  const std::lock_guard lock(mutex_);
  faulted_ = outcome;
  queue_.clear();
}

void ServiceHandler::set_running() {
  const std::lock_guard lock(mutex_);
  faulted_.reset();
  offered_id_ = 0;
}

bool ServiceHandler::take_fault_reset() {
  const std::lock_guard lock(mutex_);
  return std::exchange(reset_requested_, false);
}

}  // namespace jointd
