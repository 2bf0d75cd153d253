#pragma once
// Several CAN buses, one loop: jointd's JointBus over one Cia402Bus per interface (an arm's
// joints split over buses because one classic CAN bus at 1 kHz carries two or three joints:
// docs/design.md, the bus load under "CANopen CiA 402 on SocketCAN").
//
// Joints: joint j is on bus bus_of_joint[j]; the drives of bus b (Cia402BusSetup::drives) are its
// joints in joint order, so joints of one bus need not be contiguous. Node-IDs are per bus.
//
// Per tick (real-time: noexcept, allocation-free whatever the number of buses):
//   read()  SYNC on every bus first, back to back (Cia402Bus::begin_cycle), then one wait over
//           all sockets with the one deadline (await_feedback), taking in every bus's frames as
//           they come, until every bus's feedback is complete or the deadline passes; then each
//           bus's feedback and faults (Cia402Bus::finish_cycle). The time from the first SYNC sent
//           to the last goes into sync_skew().
//   write() every bus's RPDOs.
//   halt()  every bus's halt, one after the other without waiting (microseconds apart).
//   io_fault() the worst fault over the buses (the first bus's of equal ones), its joint the
//           arm's; where(joint) names the bus and node for the message. A fault on one bus is a
//           status of read() like any other: the loop stops all joints by its reaction.
// Lifecycle (not real-time): configure() and activate() run on every bus at once, a thread per
// bus, joined; the first bus's exception (in bus order) is rethrown as CanError (hal::EnableRefused
// as itself) prefixed with "bus NAME: ". In activate(), a bus that is enabled before the others
// keeps its SYNC running (its SyncKeeper, hal/can/sync_keeper.hpp) until the loop's first read(),
// so that no drive's SYNC watchdog fires while the slowest bus enables; the answers are taken in
// by that read(). deactivate() (noexcept) likewise on every bus at once. With one bus no thread is
// started and no prefix added: a one-bus arm behaves exactly as its Cia402Bus.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can/cia402_master.hpp"
#include "hal/joint_bus.hpp"

namespace jointd::can {

/// Where a joint's drive is, for messages ("bus can1, node 2").
struct DriveLocation {
  std::size_t bus = 0;        ///< index of the bus in the arm
  std::string_view bus_name;  ///< Cia402BusSetup::name, or its interface when that is empty
  std::string_view interface;
  NodeId node = *NodeId::from(1);
};

/// The SYNC skew of the ticks so far: from the first bus's SYNC sent to the last bus's, measured
/// on CLOCK_MONOTONIC each tick (0 with one bus). Real-time: add() is noexcept, allocation-free.
class SyncSkew {
 public:
  void add(std::chrono::nanoseconds skew) noexcept {
    if (skew > max_) max_ = skew;
    sum_ += skew;
    ++samples_;
  }
  std::chrono::nanoseconds max() const noexcept { return max_; }
  std::chrono::nanoseconds mean() const noexcept {
    return samples_ == 0 ? std::chrono::nanoseconds{0} : sum_ / static_cast<std::int64_t>(samples_);
  }
  std::uint64_t samples() const noexcept { return samples_; }

 private:
  std::chrono::nanoseconds max_{0};
  std::chrono::nanoseconds sum_{0};
  std::uint64_t samples_ = 0;
};

class Cia402Arm final : public hal::JointBus {
 public:
  /// Throws CanError when bus_of_joint does not fit the buses: a bus index out of range, a bus
  /// whose joint count is not its drive count (or none), more than kMaxJoints joints.
  Cia402Arm(std::vector<std::unique_ptr<Cia402Bus>> buses, std::vector<std::size_t> bus_of_joint);
  /// One Cia402Bus per setup, each opening its interface in configure().
  Cia402Arm(std::vector<Cia402BusSetup> buses, std::vector<std::size_t> bus_of_joint);
  ~Cia402Arm() override;

  std::size_t joint_count() const noexcept override { return joints_.size(); }
  void configure() override;
  void activate() override;
  void deactivate() noexcept override;
  /// Cia402Bus::observe_disabled on every bus at once (jointd --commission).
  void observe_disabled(std::chrono::nanoseconds duration);

  hal::IoStatus read(hal::Clock::time_point feedback_deadline,
                     JointArray<hal::JointFeedback>& feedback) noexcept override;
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override;
  void halt(hal::DriveStop stop) noexcept override;
  hal::IoFault io_fault() const noexcept override { return io_fault_; }
  /// Each joint's drive, with the index of its bus.
  void drive_states(std::span<hal::DriveState> out) const noexcept override;

  std::size_t bus_count() const noexcept { return buses_.size(); }
  Cia402Bus& bus(std::size_t b) noexcept { return *buses_[b]; }
  const Cia402Bus& bus(std::size_t b) const noexcept { return *buses_[b]; }
  DriveLocation where(std::size_t joint) const noexcept;
  const DriveStatus& status(std::size_t joint) const noexcept;
  /// Cia402Bus::last_feedback of the joint's drive.
  const hal::JointFeedback& last_feedback(std::size_t joint) const noexcept;
  double rated_torque_nm(std::size_t joint) const noexcept;
  /// Cia402Bus::read_back and device_name of the joint's drive (jointd --commission).
  DriveReadBack read_back(std::size_t joint);
  const std::string& device_name(std::size_t joint) const noexcept;
  const SyncSkew& sync_skew() const noexcept { return skew_; }
  /// The matching's counts (DriveStatus) and the kernel's drops, summed over buses and drives.
  MatchingCounts matching_counts() const noexcept;

  /// The one wait's budget: the largest bus's Cia402Bus::feedback_budget().
  std::chrono::nanoseconds feedback_budget() const noexcept;
  /// Each bus's Cia402Bus::budget_warning(), named; nullopt when none has one. Not real-time.
  std::optional<std::string> budget_warning() const;
  /// Each bus's report, named when there are several buses. Not real-time.
  const std::string& setup_report() const noexcept { return setup_report_; }
  const std::string& stop_report() const noexcept { return stop_report_; }
  /// Each bus's Cia402Bus::latency_report(loop_budget), named when there are several. Not real-time.
  std::string latency_report(std::chrono::nanoseconds loop_budget) const;

 private:
  struct Place {
    std::size_t bus = 0;
    std::size_t drive = 0;  ///< index on that bus
  };
  std::string_view name_of(std::size_t b) const noexcept;
  /// Runs step on every bus at once (see the header comment); rethrows the first failure.
  template <typename Step>
  void on_every_bus(Step step);
  /// Each bus's report (setup or stop), named when there are several buses.
  template <typename Report>
  std::string joined(Report report) const;
  hal::IoFault arm_fault(std::size_t b) const noexcept;

  std::vector<std::unique_ptr<Cia402Bus>> buses_;
  std::array<Cia402Bus*, kMaxJoints> raw_{};  ///< buses_ for await_feedback
  std::vector<Place> joints_;
  std::vector<std::array<std::uint32_t, kMaxJoints>> arm_joint_;  ///< [bus][drive] → joint
  std::vector<JointArray<hal::JointFeedback>> bus_feedback_;      ///< per bus, per tick
  std::vector<JointArray<double>> bus_torque_nm_;                 ///< per bus, per tick
  SyncSkew skew_;
  hal::IoFault io_fault_;
  std::string setup_report_;
  std::string stop_report_;
};

}  // namespace jointd::can
