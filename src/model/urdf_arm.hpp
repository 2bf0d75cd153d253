#pragma once
// ArmDynamics of a serial chain read from a URDF (urdfdom), computed with Orocos KDL:
//   inverse_dynamics  ChainIdSolver_RNE (recursive Newton–Euler) + friction(q̇)
//   gravity           ChainDynParam::JntToGravity
//   forward_dynamics  q̈ = M⁻¹·(τ − C·q̇ − g − friction(q̇)): ChainDynParam's M, C·q̇, g and a
//                     Cholesky (LLT) solve, all on storage sized at construction.
// The chain runs from base_link to tip_link: one KDL segment per URDF joint on the way, its frame
// the joint's origin, fixed joints kept as rigid segments (their links' inertia counts), a link
// without <inertial> massless (model/urdf_to_kdl.hpp does the conversion).
//
// Friction per joint, from <dynamics damping friction>:
//   friction(q̇) = damping·q̇ + friction·tanh(q̇ / kCoulombSmoothing_rad_s)
// the Coulomb term smoothed so that the feedforward and the plant stay continuous through q̇ = 0.
//
// Construction reads and checks the URDF and may throw UrdfError; afterwards every method but
// clone() is noexcept and allocation-free. Not thread-safe (KDL joints cache their last pose):
// one clone per thread.

#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/arm_dynamics.hpp"

namespace jointd {

/// A URDF that cannot be used: the message names the file (or "<string>") and the element.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Revolute (bounded) and continuous (unbounded) joints are driven; jointd's units are rad and
/// N·m, so prismatic, planar and floating joints are refused at construction.
enum class UrdfJointType { revolute, continuous };

/// One driven joint as the URDF gives it. Absent limits are ±infinity.
struct UrdfJoint {
  std::string name;
  UrdfJointType type = UrdfJointType::revolute;
  double lower_rad = 0.0;       ///< continuous: −infinity
  double upper_rad = 0.0;       ///< continuous: +infinity
  double velocity_rad_s = 0.0;  ///< <limit velocity>, +infinity without <limit>
  double effort_nm = 0.0;       ///< <limit effort>, +infinity without <limit>
  double damping_nms = 0.0;     ///< <dynamics damping>, viscous, N·m per rad/s
  double friction_nm = 0.0;     ///< <dynamics friction>, Coulomb, N·m
};

/// Gravity in the base link's frame, m/s².
struct GravityVector {
  double x = 0.0;
  double y = 0.0;
  double z = -9.81;
};

class UrdfArm final : public ArmDynamics {
 public:
  /// Half-width of the Coulomb friction's smoothing, rad/s: at |q̇| = ε the friction is
  /// tanh(1) ≈ 76 % of its full value, at 3ε 99.5 %.
  static constexpr double kCoulombSmoothing_rad_s = 0.01;

  static UrdfArm from_urdf_file(const std::string& path, const std::string& base_link, const std::string& tip_link,
                                GravityVector gravity_m_s2 = {});
  /// `source_name` names the text in error messages.
  static UrdfArm from_urdf_string(const std::string& urdf_xml, const std::string& base_link,
                                  const std::string& tip_link, GravityVector gravity_m_s2 = {},
                                  const std::string& source_name = "<string>");

  UrdfArm(UrdfArm&&) noexcept;
  UrdfArm& operator=(UrdfArm&&) noexcept;
  ~UrdfArm() override;

  std::size_t dof() const noexcept override;
  /// The driven joints in chain order (base to tip).
  const std::vector<UrdfJoint>& joints() const noexcept;

  void inverse_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> qdd,
                        std::span<double> tau) noexcept override;
  void gravity(std::span<const double> q, std::span<double> g) noexcept override;
  void forward_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> tau,
                        std::span<double> qdd) noexcept override;
  std::unique_ptr<ArmDynamics> clone() const override;

  /// M(q), row-major dof()×dof().
  void mass_matrix(std::span<const double> q, std::span<double> m_row_major) noexcept;
  /// C(q, q̇)·q̇.
  void coriolis(std::span<const double> q, std::span<const double> qd, std::span<double> c) noexcept;
  /// friction(q̇) of every joint (the formula above).
  void friction(std::span<const double> qd, std::span<double> f) const noexcept;

 private:
  struct Kdl;  // the chain and its solvers, on the heap: KDL solvers keep a reference to the chain
  explicit UrdfArm(std::unique_ptr<Kdl> kdl);
  std::unique_ptr<Kdl> kdl_;
};

}  // namespace jointd
