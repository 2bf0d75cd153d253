#include "daemon/service_learning.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "control/tracking_metrics.hpp"

namespace jointd {

ServiceLearning::ServiceLearning(const DaemonConfig& config)
    // The delay the learning looks through is the drive's (the simulated one's), from a command to
    // its torque acting, not the controller's assumption of it: as jointsim runs the file.
    : config_(config), settings_(config.learning), delay_ticks_(config.command_delay_ticks()) {}

void ServiceLearning::prepare(const std::string& name, LoopPlan& plan) {
  if (!runs_.empty() && runs_.back().plan_id == 0) runs_.pop_back();  // prepared, never offered
  if (!enabled()) return;
  const NamedTrajectory* named = config_.service.find_trajectory(name);
  if (!named) return;
  const auto [it, first] = learned_.try_emplace(name);
  Learned& l = it->second;
  if (first) {
    for (const NamedTrajectoryJoint& nj : named->joints) {
      const DaemonJoint& joint = config_.joints.at(nj.joint);
      const TrajectoryTable& table = plan.tables.at(nj.joint);
      l.joints.push_back(nj.joint);
      l.start_rad.push_back(table.at(0).position_rad);
      l.learners.emplace_back(settings_, joint.model, joint.gains, table, table.size(), config_.control_period_s,
                              delay_ticks_);
      l.e_max_rad.emplace_back();
      l.last_e_max_rad.push_back(0.0);
    }
  }
  for (std::size_t i = 0; i < l.joints.size(); ++i) {
    const TrajectoryTable& table = plan.tables.at(l.joints[i]);
    const double start_rad = table.at(0).position_rad;
    if (std::abs(start_rad - l.start_rad[i]) > kStartToleranceRad || table.size() != l.learners[i].ticks()) {
      spdlog::info(
          "learning: trajectory '{}' starts joint {} at {:.6g} rad, not at {:.6g} rad as its first "
          "repetition did: this run is not a repetition (no correction, nothing learned)",
          name, config_.joints[l.joints[i]].name, start_rad, l.start_rad[i]);
      return;
    }
  }
  plan.learning.assign(plan.tables.size(), nullptr);
  std::vector<std::size_t> samples(plan.tables.size(), 0);
  for (std::size_t i = 0; i < l.joints.size(); ++i) {
    const std::size_t j = l.joints[i];
    // The loop gets a copy: this one learns again while the loop may still hold the plan.
    plan.learning[j] = std::make_shared<const IterativeLearning>(l.learners[i]);
    samples[j] = plan.tables[j].size();
  }
  plan.errors = std::make_shared<PlanErrors>(samples);
  runs_.push_back(Run{name, plan.errors, 0});
}

void ServiceLearning::offered(std::uint64_t plan_id) {
  if (!runs_.empty() && runs_.back().plan_id == 0) runs_.back().plan_id = plan_id;
}

bool ServiceLearning::awaiting(const std::string& trajectory) const noexcept {
  return std::any_of(runs_.begin(), runs_.end(), [&](const Run& r) { return r.trajectory == trajectory; });
}

void ServiceLearning::update(const LoopSnapshot& now) {
  std::optional<Lesson> lesson = take_lesson(now);
  if (!lesson) return;
  lesson->learn();
  commit(std::move(*lesson));
}

std::optional<ServiceLearning::Lesson> ServiceLearning::take_lesson(const LoopSnapshot& now) {
  // The oldest run first: the loop follows the runs in the order they were offered.
  while (!runs_.empty()) {
    const Run& run = runs_.front();
    if (run.plan_id == 0) return std::nullopt;           // prepared, not offered yet
    if (now.plan_id < run.plan_id) return std::nullopt;  // offered, not taken yet
    if (now.plan_id == run.plan_id && follows_table(now.mode) && now.fault == 0 && now.plan_sample < now.plan_samples)
      return std::nullopt;  // under way
    // Left, or at its end: followed to its end when every named joint's last sample has its error
    // (the snapshot that shows this was published after it was recorded, and the loop records no
    // more for this plan). A fault while on it teaches nothing; nor does a run the loop dropped
    // untaken (a stop), which has no error recorded.
    const Learned& l = learned_.at(run.trajectory);
    bool to_end = now.plan_id > run.plan_id || now.fault == 0;
    for (std::size_t j : l.joints) {
      const std::span<const double> e = run.errors->joint(j);
      to_end = to_end && !e.empty() && std::isfinite(e.back());
    }
    if (!to_end) {
      runs_.pop_front();  // stopped or faulted before its end
      continue;
    }
    Lesson lesson;
    lesson.trajectory = run.trajectory;
    lesson.errors = run.errors;
    lesson.joints = l.joints;
    lesson.learners = l.learners;
    // Repetitions 1 … K−1 learn; from K on the correction stays as learned.
    lesson.learns = l.repetitions + 1 < static_cast<std::size_t>(settings_.repetitions);
    return lesson;
  }
  return std::nullopt;
}

void ServiceLearning::Lesson::learn() {
  e_max_rad.clear();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::span<const double> error_rad = errors->joint(joints[i]);
    TrackingMetrics m;
    for (double e : error_rad)
      if (std::isfinite(e)) m.add(e);
    e_max_rad.push_back(m.e_max_rad());
    if (learns) learners[i].learn(error_rad);
  }
}

void ServiceLearning::commit(Lesson lesson) {
  // Its run is the oldest, unless abandon() came between take_lesson() and here.
  if (!runs_.empty() && runs_.front().errors == lesson.errors) runs_.pop_front();
  Learned& l = learned_.at(lesson.trajectory);
  ++l.repetitions;
  const auto k = static_cast<std::size_t>(settings_.repetitions);
  std::string e_max;
  for (std::size_t i = 0; i < l.joints.size(); ++i) {
    if (l.repetitions <= k) l.e_max_rad[i].push_back(lesson.e_max_rad[i]);
    l.last_e_max_rad[i] = lesson.e_max_rad[i];
    if (lesson.learns) l.learners[i] = std::move(lesson.learners[i]);
    e_max += fmt::format("{}{} {:.3e} rad", i ? ", " : "", config_.joints[l.joints[i]].name, lesson.e_max_rad[i]);
  }
  spdlog::info("learning: trajectory '{}' repetition {}: E_max {}{}", lesson.trajectory, l.repetitions, e_max,
               lesson.learns        ? "; its correction learned from it"
               : l.repetitions == k ? "; learning.repetitions reached: the correction stays as learned"
                                    : "");
}

nlohmann::json ServiceLearning::status() const {
  if (!enabled()) return nullptr;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [name, l] : learned_) {
    if (l.repetitions == 0) continue;
    nlohmann::json joints = nlohmann::json::array();
    for (std::size_t i = 0; i < l.joints.size(); ++i)
      joints.push_back({{"name", config_.joints[l.joints[i]].name},
                        {"e_max_rad", l.e_max_rad[i]},
                        {"last_e_max_rad", l.last_e_max_rad[i]}});
    list.push_back({{"trajectory", name},
                    {"repetitions", l.repetitions},
                    {"learning", l.repetitions + 1 < static_cast<std::size_t>(settings_.repetitions)},
                    {"joints", joints}});
  }
  return list;
}

}  // namespace jointd
