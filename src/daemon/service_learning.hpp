#pragma once
// Iterative learning across repetitions of a named service trajectory (docs/operating.md;
// control/iterative_learning.hpp). With `learning.repetitions` K > 0 in jointd's config, every run
// of a trajectory of `service.trajectories` is a repetition of it: the loop records each named
// joint's error over the run's table (loop/plan_errors.hpp), and once the loop has followed the
// table to its end, that error teaches the joint's correction table (IterativeLearning::learn, here,
// off the RT thread); the next run of the same trajectory hands the correction to the loop with its
// plan (LoopPlan::learning), and the control step adds it to the feedforward. As in jointsim's
// learning run (sim/learning_run.hpp), repetitions 1 … K−1 each learn and repetition K is the
// first that does not: from there on the correction stays as learned, so that a converged table
// does not wander with the noise of later runs.
//
// A repetition repeats the first one: every named joint starts where it started then (θ_d within
// kStartToleranceRad). Runs of different trajectories may be in flight together (a move queued
// behind another starts in the tick the other ends); a run waits only for the run of its own
// trajectory before it, whose error its correction is learned from. A run from elsewhere is not a repetition: it runs
// without the correction and teaches nothing. A run that does not end as planned (a stop, a fault, a reset) teaches
// nothing either. Each repetition's E_max per joint is logged and listed by status().
//
// Not real-time; allocates. Not thread-safe: the service handler calls it under its mutex, except
// Lesson::learn(), which touches only its lesson.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/daemon_config.hpp"
#include "control/iterative_learning.hpp"
#include "loop/control_loop.hpp"
#include "loop/plan_errors.hpp"

namespace jointd {

class ServiceLearning {
 public:
  /// How far (rad) a named joint's θ_d may start from the first repetition's start: the hold at
  /// the end of a move settles to 1e-9 rad (trajectory/trajectory_table.hpp).
  static constexpr double kStartToleranceRad = 1e-6;

  /// Off unless config.learning.enabled().
  explicit ServiceLearning(const DaemonConfig& config);

  bool enabled() const noexcept { return settings_.enabled(); }

  /// Makes `plan`, a run of the named trajectory `name` built from the config, a repetition:
  /// each named joint's correction so far goes into plan.learning and a record of its errors
  /// into plan.errors. Then offered() once the loop has the plan. Nothing when learning is off
  /// or the run is not a repetition (logged).
  void prepare(const std::string& name, LoopPlan& plan);
  /// The plan prepare() made has been offered to the loop as `plan_id` (a plan that is not
  /// offered is forgotten by the next prepare()). Plans are offered in the order the loop takes
  /// them.
  void offered(std::uint64_t plan_id);
  /// From the loop's snapshot: learns from the offered repetition once it has been followed to its
  /// end — the snapshot shows its end, or the loop has left it with its last sample's error
  /// recorded (a queued move follows it in the next tick) — and forgets it when the loop has left
  /// it before its end (a stop, a fault).
  void update(const LoopSnapshot& now);

  /// update() in three steps, so that the learning itself (IterativeLearning::learn over the
  /// whole table) runs off the caller's lock: take_lesson() (cheap) returns the oldest repetition
  /// in flight once followed to its end, with copies of what learning changes; Lesson::learn()
  /// learns (no access to this object); commit() keeps its result. Between take_lesson() and
  /// commit() the next repetition of the same trajectory waits (awaiting() stays true).
  class Lesson {
   public:
    /// Learns from the repetition's errors; the expensive part.
    void learn();

   private:
    friend class ServiceLearning;
    std::string trajectory;
    std::shared_ptr<PlanErrors> errors;
    std::vector<std::size_t> joints;
    std::vector<IterativeLearning> learners;  // copies; learned into when `learns`
    bool learns = false;
    std::vector<double> e_max_rad;  // per joint, computed by learn()
  };
  std::optional<Lesson> take_lesson(const LoopSnapshot& now);
  void commit(Lesson lesson);
  /// The repetitions in flight will not end as planned (the loop halted on a fault).
  void abandon() noexcept { runs_.clear(); }
  /// A repetition of `trajectory` is prepared or offered and not yet learned from (or forgotten):
  /// the next one must wait for it, since its correction is learned from it.
  bool awaiting(const std::string& trajectory) const noexcept;

  /// null when learning is off; else one entry per trajectory with a completed repetition:
  /// {trajectory, repetitions (completed), learning (the next one still learns), joints: [{name,
  /// e_max_rad: [repetition 1 … min(repetitions, K)],
  /// last_e_max_rad}]}.
  nlohmann::json status() const;

 private:
  struct Learned {                               // one named trajectory
    std::vector<std::size_t> joints;             // the joints it names
    std::vector<double> start_rad;               // their θ_d at the first repetition's start
    std::vector<IterativeLearning> learners;     // per named joint
    std::size_t repetitions = 0;                 // completed
    std::vector<std::vector<double>> e_max_rad;  // per named joint, repetitions 1 … K
    std::vector<double> last_e_max_rad;          // per named joint, the last repetition's
  };
  struct Run {  // a repetition prepared or offered, not yet learned from or forgotten
    std::string trajectory;
    std::shared_ptr<PlanErrors> errors;
    std::uint64_t plan_id = 0;  // 0: prepared, not offered
  };

  const DaemonConfig& config_;
  LearningSettings settings_;
  int delay_ticks_;
  std::map<std::string, Learned> learned_;
  std::deque<Run> runs_;  // in the order the loop takes them; only the last may be unoffered
};

}  // namespace jointd
