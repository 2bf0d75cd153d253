#include "hal/can/cia402_arm.hpp"

#include <algorithm>
#include <exception>
#include <thread>
#include <utility>

#include "hal/can/can_error.hpp"

namespace jointd::can {

namespace {

std::vector<std::unique_ptr<Cia402Bus>> buses_of(std::vector<Cia402BusSetup> setups) {
  std::vector<std::unique_ptr<Cia402Bus>> buses;
  for (Cia402BusSetup& s : setups) buses.push_back(std::make_unique<Cia402Bus>(std::move(s)));
  return buses;
}

}  // namespace

Cia402Arm::Cia402Arm(std::vector<std::unique_ptr<Cia402Bus>> buses, std::vector<std::size_t> bus_of_joint)
    : buses_(std::move(buses)), arm_joint_(buses_.size()), bus_feedback_(buses_.size()), bus_torque_nm_(buses_.size()) {
  if (buses_.empty() || buses_.size() > kMaxJoints)
    throw CanError("an arm needs 1 to " + std::to_string(kMaxJoints) + " CAN buses, not " +
                   std::to_string(buses_.size()));
  if (bus_of_joint.size() > kMaxJoints)
    throw CanError(std::to_string(bus_of_joint.size()) + " joints: at most " + std::to_string(kMaxJoints));
  std::vector<std::size_t> on_bus(buses_.size(), 0);
  for (std::size_t j = 0; j < bus_of_joint.size(); ++j) {
    const std::size_t b = bus_of_joint[j];
    if (b >= buses_.size())
      throw CanError("joint " + std::to_string(j) + " is on bus " + std::to_string(b) + " of " +
                     std::to_string(buses_.size()));
    if (on_bus[b] < kMaxJoints) arm_joint_[b][on_bus[b]] = static_cast<std::uint32_t>(j);
    joints_.push_back({b, on_bus[b]++});
  }
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    if (on_bus[b] == 0 || on_bus[b] != buses_[b]->joint_count())
      throw CanError("bus " + std::string(name_of(b)) + " has " + std::to_string(buses_[b]->joint_count()) +
                     " drive(s) but " + std::to_string(on_bus[b]) + " joint(s) name it");
    raw_[b] = buses_[b].get();
    bus_feedback_[b] = JointArray<hal::JointFeedback>(on_bus[b]);
    bus_torque_nm_[b] = JointArray<double>(on_bus[b]);
  }
}

Cia402Arm::Cia402Arm(std::vector<Cia402BusSetup> buses, std::vector<std::size_t> bus_of_joint)
    : Cia402Arm(buses_of(std::move(buses)), std::move(bus_of_joint)) {}

Cia402Arm::~Cia402Arm() { deactivate(); }

std::string_view Cia402Arm::name_of(std::size_t b) const noexcept {
  const Cia402BusSetup& s = buses_[b]->setup();
  return s.name.empty() ? std::string_view(s.interface) : std::string_view(s.name);
}

DriveLocation Cia402Arm::where(std::size_t joint) const noexcept {
  const Place p = joints_[joint];
  const Cia402BusSetup& s = buses_[p.bus]->setup();
  return {p.bus, name_of(p.bus), s.interface, s.drives[p.drive].node};
}

const DriveStatus& Cia402Arm::status(std::size_t joint) const noexcept {
  return buses_[joints_[joint].bus]->status(joints_[joint].drive);
}

double Cia402Arm::rated_torque_nm(std::size_t joint) const noexcept {
  return buses_[joints_[joint].bus]->rated_torque_nm(joints_[joint].drive);
}

DriveReadBack Cia402Arm::read_back(std::size_t joint) {
  return buses_[joints_[joint].bus]->read_back(joints_[joint].drive);
}

const std::string& Cia402Arm::device_name(std::size_t joint) const noexcept {
  return buses_[joints_[joint].bus]->device_name(joints_[joint].drive);
}

std::chrono::nanoseconds Cia402Arm::feedback_budget() const noexcept {
  std::chrono::nanoseconds budget{0};
  for (const auto& b : buses_) budget = std::max(budget, b->feedback_budget());
  return budget;
}

template <typename Report>
std::string Cia402Arm::joined(Report report) const {
  if (buses_.size() == 1) return std::string(report(*buses_[0]));
  std::string all;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const std::string& r = report(*buses_[b]);
    if (!r.empty()) all += (all.empty() ? "" : "; ") + std::string("bus ") + std::string(name_of(b)) + ": " + r;
  }
  return all;
}

std::optional<std::string> Cia402Arm::budget_warning() const {
  std::string w = joined([](const Cia402Bus& b) { return b.budget_warning().value_or(""); });
  if (w.empty()) return std::nullopt;
  return w;
}

template <typename Step>
void Cia402Arm::on_every_bus(Step step) {
  if (buses_.size() == 1) return step(*buses_[0]);
  std::vector<std::exception_ptr> failed(buses_.size());
  {
    std::vector<std::jthread> threads;  // one that cannot be started throws: the started ones are joined
    for (std::size_t b = 0; b < buses_.size(); ++b)
      threads.emplace_back([&, b] {
        try {
          step(*buses_[b]);
        } catch (...) {
          failed[b] = std::current_exception();
        }
      });
  }  // joined
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    if (!failed[b]) continue;
    try {
      std::rethrow_exception(failed[b]);
    } catch (const hal::EnableRefused& e) {
      throw hal::EnableRefused("bus " + std::string(name_of(b)) + ": " + e.what());
    } catch (const std::exception& e) {
      throw CanError("bus " + std::string(name_of(b)) + ": " + e.what());
    }
  }
}

void Cia402Arm::configure() {
  on_every_bus([](Cia402Bus& b) { b.configure(); });
  setup_report_ = joined([](const Cia402Bus& b) -> const std::string& { return b.setup_report(); });
}

void Cia402Arm::activate() {
  // Each bus keeps its SYNC running once enabled (its SyncKeeper) until the loop's first read():
  // the slowest bus enabling leaves no hole on the others.
  on_every_bus([](Cia402Bus& b) { b.activate(); });
}

const hal::JointFeedback& Cia402Arm::last_feedback(std::size_t joint) const noexcept {
  return buses_[joints_[joint].bus]->last_feedback(joints_[joint].drive);
}

void Cia402Arm::observe_disabled(std::chrono::nanoseconds duration) {
  on_every_bus([duration](Cia402Bus& b) { b.observe_disabled(duration); });
}

void Cia402Arm::deactivate() noexcept {
  try {
    on_every_bus([](Cia402Bus& b) { b.deactivate(); });
  } catch (...) {
    // A thread that could not be started: the rest one after the other (a bus already
    // deactivated returns at once).
    for (const auto& b : buses_) b->deactivate();
  }
  try {
    stop_report_ = joined([](const Cia402Bus& b) -> const std::string& { return b.stop_report(); });
  } catch (...) {
    // No memory for the report: the drives are stopped all the same.
  }
}

MatchingCounts Cia402Arm::matching_counts() const noexcept {
  MatchingCounts s;
  for (const auto& b : buses_) {
    s.rx_dropped += b->rx_dropped();
    s.rx_drop_ticks += b->rx_drop_ticks();
    for (std::size_t d = 0; d < b->joint_count(); ++d) {
      const DriveStatus& st = b->status(d);
      s.missed_syncs += st.missed_syncs;
      s.late_answers += st.late_answers;
      s.duplicate_tpdos += st.duplicate_tpdos;
      s.pdo_length_exceeded += st.pdo_length_exceeded;
      s.short_tpdos += st.short_tpdos;
    }
  }
  return s;
}

std::string Cia402Arm::latency_report(std::chrono::nanoseconds loop_budget) const {
  return joined([&](const Cia402Bus& b) { return b.latency_report(loop_budget); });
}

hal::IoFault Cia402Arm::arm_fault(std::size_t b) const noexcept {
  const hal::IoFault f = buses_[b]->io_fault();
  return {f.kind, arm_joint_[b][f.joint]};
}

hal::IoStatus Cia402Arm::read(hal::Clock::time_point deadline, JointArray<hal::JointFeedback>& feedback) noexcept {
  const std::size_t n = buses_.size();
  // Every bus's hand-over first (Cia402Bus::take_over_sync), then the SYNCs back to back; the
  // budget is the time after them, whatever the hand-overs waited.
  const hal::Clock::time_point entered = hal::Clock::now();
  for (std::size_t b = 0; b < n; ++b) buses_[b]->take_over_sync();
  deadline += hal::Clock::now() - entered;
  hal::Clock::time_point first_sync{}, last_sync{};
  for (std::size_t b = 0; b < n; ++b) {
    buses_[b]->begin_cycle();
    last_sync = hal::Clock::now();
    if (b == 0) first_sync = last_sync;
  }
  skew_.add(last_sync - first_sync);
  await_feedback({raw_.data(), n}, deadline);
  hal::IoStatus worst = hal::IoStatus::ok;
  for (std::size_t b = 0; b < n; ++b) {
    const hal::IoStatus s = buses_[b]->finish_cycle(bus_feedback_[b]);
    if (s > worst) {
      worst = s;
      io_fault_ = arm_fault(b);
    }
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) feedback[j] = bus_feedback_[joints_[j].bus][joints_[j].drive];
  return worst;
}

void Cia402Arm::drive_states(std::span<hal::DriveState> out) const noexcept {
  for (std::size_t j = 0; j < joints_.size() && j < out.size(); ++j) {
    out[j] = buses_[joints_[j].bus]->drive_state(joints_[j].drive);
    out[j].bus = static_cast<std::uint8_t>(joints_[j].bus);
  }
}

hal::IoStatus Cia402Arm::write(const JointArray<double>& torque_nm) noexcept {
  for (std::size_t j = 0; j < joints_.size(); ++j) bus_torque_nm_[joints_[j].bus][joints_[j].drive] = torque_nm[j];
  hal::IoStatus worst = hal::IoStatus::ok;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const hal::IoStatus s = buses_[b]->write(bus_torque_nm_[b]);
    if (s > worst) {
      worst = s;
      io_fault_ = arm_fault(b);
    }
  }
  return worst;
}

void Cia402Arm::halt(hal::DriveStop stop) noexcept {
  for (const auto& b : buses_) b->halt(stop);
}

}  // namespace jointd::can
