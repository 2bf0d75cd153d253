#include "hal/can/bus_timing.hpp"

#include <cmath>
#include <cstdio>

#include "hal/can/bus_load.hpp"

namespace jointd::can {

namespace {

std::uint8_t sync_data_bytes(std::uint8_t sync_counter_overflow) noexcept { return sync_counter_overflow > 0 ? 1 : 0; }

std::chrono::nanoseconds bit_time(unsigned bits, double bitrate_bit_s) noexcept {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::ceil(bits * 1e9 / bitrate_bit_s)));
}

// "72.5", "106", "39": three significant digits, whole numbers from 100 up.
std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, fraction >= 1.0 ? "%.0f %%" : "%.3g %%", 100.0 * fraction);
  return buf;
}

std::string ms(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g ms", 1e-6 * static_cast<double>(d.count()));
  return buf;
}

std::string bitrate_text(double bitrate_bit_s) {
  char buf[32];
  if (bitrate_bit_s >= 1e6)
    std::snprintf(buf, sizeof buf, "%.4g Mbit/s", bitrate_bit_s / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.4g kbit/s", bitrate_bit_s / 1e3);
  return buf;
}

std::string rate_text(std::chrono::nanoseconds period) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g Hz", 1e9 / static_cast<double>(period.count()));
  return buf;
}

constexpr std::string_view kOptions =
    "put some joints on another bus (can.buses), use the compact mapping (drive.mapping: compact, "
    "docs/drives.md) or a longer control_period_s";

}  // namespace

CycleBits cycle_bits(std::span<const DriveSetup> drives, std::uint8_t sync_counter_overflow) noexcept {
  CycleBits b;
  b.sync = frame_bits_worst_case(sync_data_bytes(sync_counter_overflow));
  for (const DriveSetup& d : drives) {
    for (const PdoLayout& t : d.mapping.tx()) {
      if (is_synchronous(t))
        b.tpdos += frame_bits_worst_case(t.dlc());
      else
        ++b.event_driven_pdos;
    }
    for (const PdoLayout& r : d.mapping.rx()) {
      if (is_synchronous(r))
        b.rpdos += frame_bits_worst_case(r.dlc());
      else
        ++b.event_driven_pdos;
    }
  }
  return b;
}

double cyclic_bus_load(std::span<const DriveSetup> drives, double rate_hz, double bitrate_bit_s,
                       std::uint8_t sync_counter_overflow) noexcept {
  double bits = frame_bits_worst_case(sync_data_bytes(sync_counter_overflow));
  for (const DriveSetup& d : drives) {
    for (const PdoLayout& r : d.mapping.rx())
      if (is_synchronous(r)) bits += frame_bits_worst_case(r.dlc());
    for (const PdoLayout& t : d.mapping.tx())
      if (is_synchronous(t)) bits += frame_bits_worst_case(t.dlc()) / static_cast<double>(t.transmission_type);
  }
  return bits * rate_hz / bitrate_bit_s;
}

std::chrono::nanoseconds cycle_feedback_bus_time(std::span<const DriveSetup> drives, double bitrate_bit_s,
                                                 std::uint8_t sync_counter_overflow) noexcept {
  const CycleBits b = cycle_bits(drives, sync_counter_overflow);
  return bit_time(b.sync + b.tpdos, bitrate_bit_s);
}

BusTimingReport check_bus_timing(std::string_view bus_name, std::span<const DriveSetup> drives,
                                 std::chrono::nanoseconds period, double bitrate_bit_s,
                                 std::uint8_t sync_counter_overflow, std::chrono::nanoseconds drive_latency,
                                 std::chrono::nanoseconds compute_allowance) {
  BusTimingReport r;
  BusTiming& t = r.timing;
  t.bits = cycle_bits(drives, sync_counter_overflow);
  const double period_s = std::chrono::duration<double>(period).count();
  t.cycle_fraction = t.bits.total() / (bitrate_bit_s * period_s);
  t.average_load = cyclic_bus_load(drives, 1.0 / period_s, bitrate_bit_s, sync_counter_overflow);
  // The SYNC and TPDOs as one stretch (cycle_feedback_bus_time), then compute, then the RPDOs.
  t.latency_chain = cycle_feedback_bus_time(drives, bitrate_bit_s, sync_counter_overflow) + drive_latency +
                    compute_allowance + bit_time(t.bits.rpdos, bitrate_bit_s);
  const bool chain_too_long = t.latency_chain > period;
  t.verdict = t.cycle_fraction > 1.0 || chain_too_long     ? BusTimingVerdict::refused
              : t.cycle_fraction > kBusTimeWarningFraction ? BusTimingVerdict::warning
                                                           : BusTimingVerdict::ok;

  r.summary = "bus " + std::string(bus_name) + ": " + std::to_string(drives.size()) +
              (drives.size() == 1 ? " drive" : " drives") + " at " + rate_text(period) + ", " +
              bitrate_text(bitrate_bit_s) + ": cycle " + std::to_string(t.bits.total()) +
              " bits = " + percent(t.cycle_fraction) + " of the period (SYNC " + std::to_string(t.bits.sync) +
              ", TPDOs " + std::to_string(t.bits.tpdos) + ", RPDOs " + std::to_string(t.bits.rpdos) +
              "), average load " + percent(t.average_load) + "; latency chain " + ms(t.latency_chain) +
              (chain_too_long ? " > " : " of ") + "the " + ms(period) + " period (drive latency " + ms(drive_latency) +
              ", compute " + ms(compute_allowance) + ")";
  if (t.bits.event_driven_pdos > 0)
    r.summary += "; " + std::to_string(t.bits.event_driven_pdos) + " event-driven PDO(s) sent on change, not counted";

  switch (t.verdict) {
    case BusTimingVerdict::refused: {
      std::string why;
      if (t.cycle_fraction > 1.0) why = "the cycle's frames need more than the period";
      if (chain_too_long)
        why += std::string(why.empty() ? "" : " and ") + "the last RPDO would reach the drives after the next SYNC";
      r.refusal = r.summary + "; refused (" + why + "): " + std::string(kOptions);
      break;
    }
    case BusTimingVerdict::warning:
      r.warning = r.summary + "; above " + percent(kBusTimeWarningFraction) +
                  ": little room left for event-driven frames, EMCYs, SDOs and retransmissions; " +
                  std::string(kOptions);
      break;
    case BusTimingVerdict::ok: break;
  }
  return r;
}

}  // namespace jointd::can
