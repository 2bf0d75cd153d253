#include "identification/pendulum_identification.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "model/command_delay.hpp"
#include "model/pendulum_regressor.hpp"

namespace jointd {

namespace {

constexpr double kZ95 = 1.959963984540054;
// A column whose RMS is below this (rad/s², rad/s, or 1 for sin θ) holds rounding, not motion.
constexpr double kNoExcitation = 1e-6;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double sample_period_s(std::span<const TrackingCsvRow> s) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < s.size(); ++i) steps.push_back(s[i].time_s - s[i - 1].time_s);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

struct Regression {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

// Windows of W periods starting at `first`, W + 1 apart (no shared samples); a window whose
// steps are not all one period (a gap in the record) is left out.
Regression build(std::span<const TrackingCsvRow> s, int w, int delay, std::size_t first, double period_s) {
  std::vector<RegressionRow> rows;
  const double tolerance_s = 1e-6 + 1e-3 * period_s;  // time_s is printed to the microsecond
  for (std::size_t a = first; a + static_cast<std::size_t>(w) < s.size(); a += static_cast<std::size_t>(w) + 1) {
    bool uniform = true;
    for (int i = 0; i < w && uniform; ++i)
      uniform = std::abs(s[a + i + 1].time_s - s[a + i].time_s - period_s) < tolerance_s;
    if (!uniform) continue;
    rows.push_back(window_row([&](int i) { return s[a + i].position_rad; },
                              [&](int i) { return s[a + i].velocity_rad_s; },
                              [&](int i) { return s[a + i - delay].torque_nm; }, w, period_s));
  }
  Regression r{Eigen::MatrixXd(rows.size(), 3), Eigen::VectorXd(rows.size())};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    r.x.row(static_cast<Eigen::Index>(i)) = rows[i].phi.transpose();
    r.y[static_cast<Eigen::Index>(i)] = rows[i].torque_nm;
  }
  return r;
}

struct Fit {
  Eigen::Vector3d p;
  Eigen::Matrix3d covariance;
  double residual_rms_nm;
  double condition_number;
  Eigen::Vector3d weakest;  // the parameter combination the data determine least (scaled)
  bool degenerate;          // a column without any excitation
};

Fit fit(const Regression& r) {
  Fit f{};
  const Eigen::Index n = r.x.rows();
  // Columns scaled to unit RMS, so that the condition number measures collinearity, not units.
  Eigen::Vector3d scale;
  for (int c = 0; c < 3; ++c) scale[c] = std::sqrt(r.x.col(c).squaredNorm() / static_cast<double>(n));
  if ((scale.array() < kNoExcitation).any()) {
    f.degenerate = true;
    for (int c = 0; c < 3; ++c) f.weakest[c] = scale[c] < kNoExcitation ? 1.0 : 0.0;
    f.condition_number = std::numeric_limits<double>::infinity();
    return f;
  }
  const Eigen::MatrixXd xs = r.x * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(xs, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector3d sv = svd.singularValues();
  f.condition_number = sv[2] > 0.0 ? sv[0] / sv[2] : std::numeric_limits<double>::infinity();
  f.weakest = svd.matrixV().col(2);
  const Eigen::Vector3d ps = svd.solve(r.y);
  f.p = ps.cwiseQuotient(scale);
  const Eigen::VectorXd residual = r.y - r.x * f.p;
  const double rss = residual.squaredNorm();
  f.residual_rms_nm = std::sqrt(rss / static_cast<double>(n));
  const double sigma2 = rss / static_cast<double>(n - 3);
  const Eigen::Matrix3d v = svd.matrixV();
  const Eigen::Matrix3d inv_scaled = v * sv.array().square().inverse().matrix().asDiagonal() * v.transpose();
  f.covariance = sigma2 * scale.cwiseInverse().asDiagonal() * inv_scaled * scale.cwiseInverse().asDiagonal();
  return f;
}

std::string weakest_combination(const Eigen::Vector3d& weakest) {
  std::string s;
  for (int c = 0; c < 3; ++c)
    if (std::abs(weakest[c]) > 0.3)
      s += (s.empty() ? "" : " and ") + std::string(kPendulumParameterNames[c]) + " (" + fmt("%.2f", weakest[c]) + ")";
  return s;
}

}  // namespace

JointIdentification identify_joint(std::span<const TrackingCsvRow> samples, const IdentificationOptions& options) {
  const std::size_t joint = samples.empty() ? 0 : samples.front().joint;
  const std::string who = "joint " + std::to_string(joint) + ": ";
  const int w = options.window_ticks;
  const std::size_t needed = options.min_windows * static_cast<std::size_t>(w + 1) + kMaxDelayTicks;
  if (samples.size() < needed)
    throw IdentificationError(who + "too few rows: " + std::to_string(samples.size()) + ", at least " +
                              std::to_string(needed) + " are needed for " + std::to_string(options.min_windows) +
                              " windows of " + std::to_string(w) +
                              " periods (use a longer record or a smaller --window-ticks)");
  const double period_s = sample_period_s(samples);
  if (!(period_s > 0.0)) throw IdentificationError(who + "time_s does not increase");

  JointIdentification out;
  out.joint = joint;
  out.period_s = period_s;
  Fit best{};
  double best_rms = std::numeric_limits<double>::infinity(), runner_up = best_rms;
  const int lo = options.delay_ticks ? *options.delay_ticks : 0;
  const int hi = options.delay_ticks ? *options.delay_ticks : kMaxDelayTicks;
  // The same windows for every delay tried, so that their residuals compare.
  const std::size_t first = static_cast<std::size_t>(hi);
  for (int d = lo; d <= hi; ++d) {
    const Regression r = build(samples, w, d, first, period_s);
    if (static_cast<std::size_t>(r.x.rows()) < options.min_windows)
      throw IdentificationError(who + "too few rows: only " + std::to_string(r.x.rows()) + " windows of " +
                                std::to_string(w) + " periods at a uniform period of " + fmt("%g", period_s) +
                                " s, at least " + std::to_string(options.min_windows) + " are needed");
    Fit f = fit(r);
    if (f.degenerate || f.condition_number > options.max_condition_number)
      throw IdentificationError(
          who + "the data do not excite the model: " +
          (f.degenerate ? std::string("a regressor column is identically zero")
                        : "condition number " + fmt("%.3g", f.condition_number) + " of the scaled regressor (limit " +
                              fmt("%g", options.max_condition_number) + ")") +
          "; the least determined is " + weakest_combination(f.weakest) +
          ". The record must accelerate the joint, move it at speed and away from θ = 0 (sin θ), not only hold it");
    if (f.residual_rms_nm < best_rms) {
      runner_up = best_rms;
      best_rms = f.residual_rms_nm;
      best = f;
      out.delay_ticks = d;
      out.windows = static_cast<std::size_t>(r.x.rows());
    } else {
      runner_up = std::min(runner_up, f.residual_rms_nm);
    }
  }
  out.delay_found = !options.delay_ticks;
  out.next_best_residual_rms_nm = out.delay_found ? runner_up : 0.0;
  out.params = to_params(best.p);
  for (int c = 0; c < 3; ++c) {
    const double se = std::sqrt(best.covariance(c, c));
    out.estimates[c] = {best.p[c], se, kZ95 * se};
  }
  out.residual_rms_nm = best.residual_rms_nm;
  out.condition_number = best.condition_number;
  // Full rank is not enough when noise alone supplies it: a record that does not accelerate the
  // joint leaves the inertia — the parameter the feedforward needs most — undetermined.
  const ParameterEstimate& inertia = out.estimates[0];
  if (!(inertia.value > 0.0) || inertia.half_width_95 > options.max_relative_inertia_interval * inertia.value)
    throw IdentificationError(who + "the data do not excite the model: inertia_kgm2 = " + fmt("%.3g", inertia.value) +
                              " ± " + fmt("%.3g", inertia.half_width_95) +
                              " (95 %), not determined. The record must accelerate the joint, move it at speed and "
                              "away from θ = 0 (sin θ), not only hold it");
  return out;
}

std::vector<JointIdentification> identify_joints(const std::vector<TrackingCsvRow>& rows,
                                                 const IdentificationOptions& options) {
  if (rows.empty()) throw IdentificationError("too few rows: the file has no data rows");
  std::size_t joints = 0;
  for (const TrackingCsvRow& r : rows) joints = std::max(joints, r.joint + 1);
  std::vector<std::vector<TrackingCsvRow>> per_joint(joints);
  for (const TrackingCsvRow& r : rows) per_joint[r.joint].push_back(r);
  std::vector<JointIdentification> out;
  for (std::size_t j = 0; j < joints; ++j) {
    if (per_joint[j].empty())
      throw IdentificationError("joint " + std::to_string(j) + ": no rows (joints must be 0 … n−1)");
    out.push_back(identify_joint(per_joint[j], options));
  }
  return out;
}

std::string model_yaml(const std::vector<JointIdentification>& joints, const std::string& source) {
  std::string s = "# Identified by jointsim identify from " + source +
                  "\n# Least squares on I·θ̈ + b·θ̇ + mgl_e·sin θ = u (window-integrated); ± is the 95 % interval.\n";
  for (const JointIdentification& j : joints) {
    s += "# joint " + std::to_string(j.joint) + ": ";
    for (int c = 0; c < 3; ++c)
      s += std::string(kPendulumParameterNames[c]) + " " + fmt("%.6g", j.estimates[c].value) + " ± " +
           fmt("%.2g", j.estimates[c].half_width_95) + ", ";
    s += "residual RMS " + fmt("%.3g", j.residual_rms_nm) + " N·m, delay " + std::to_string(j.delay_ticks) +
         " tick(s)\n";
  }
  s += "joints:\n";
  for (const JointIdentification& j : joints) {
    // A config requires b ≥ 0 and mgl_e ≥ 0; an estimate just below zero is zero within its noise.
    s += "  - model: {inertia_kgm2: " + fmt("%.9g", j.params.inertia_kgm2) +
         ", damping_nms: " + fmt("%.9g", std::max(0.0, j.params.damping_nms)) +
         ", gravity_torque_nm: " + fmt("%.9g", std::max(0.0, j.params.gravity_torque_nm)) + "}\n";
  }
  return s;
}

std::string identification_report(const std::vector<JointIdentification>& joints) {
  std::string s;
  for (const JointIdentification& j : joints) {
    s += "joint " + std::to_string(j.joint) + ": " + std::to_string(j.windows) + " windows at " +
         fmt("%g", j.period_s * 1e3) + " ms, command delay " + std::to_string(j.delay_ticks) + " tick(s)";
    if (j.delay_found)
      s += " (found: smallest residual; the next best delay leaves " + fmt("%.3g", j.next_best_residual_rms_nm) +
           " N·m)";
    s += "\n";
    for (int c = 0; c < 3; ++c) {
      char line[200];
      std::snprintf(line, sizeof line, "  %-18s %12.6g ± %-10.3g (95 %%)  standard error %.3g\n",
                    kPendulumParameterNames[c], j.estimates[c].value, j.estimates[c].half_width_95,
                    j.estimates[c].standard_error);
      s += line;
    }
    s += "  residual RMS " + fmt("%.4g", j.residual_rms_nm) + " N·m, condition number " +
         fmt("%.3g", j.condition_number) + " (column-scaled regressor)\n";
    for (int c = 1; c < 3; ++c)
      if (j.estimates[c].value < 0.0)
        s += "  note: " + std::string(kPendulumParameterNames[c]) + " is negative; the model file holds 0\n";
  }
  return s;
}

}  // namespace jointd
