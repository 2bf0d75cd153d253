#include "model/urdf_arm.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include "model/urdf_to_kdl.hpp"

namespace jointd {
namespace {

/// Keeps urdfdom's messages (console_bridge) while it parses, for the exception, instead of
/// letting them go to stderr. Start-up only: console_bridge's handler is process-wide.
class CapturedUrdfdomMessages : public console_bridge::OutputHandler {
 public:
  CapturedUrdfdomMessages() : previous_(console_bridge::getOutputHandler()) { console_bridge::useOutputHandler(this); }
  ~CapturedUrdfdomMessages() override { console_bridge::useOutputHandler(previous_); }
  CapturedUrdfdomMessages(const CapturedUrdfdomMessages&) = delete;
  CapturedUrdfdomMessages& operator=(const CapturedUrdfdomMessages&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  const std::string& errors() const { return errors_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string errors_;
};

/// friction(q̇) of one joint (urdf_arm.hpp): the one formula of the feedforward and the plant.
double friction_nm(const UrdfJoint& joint, double velocity_rad_s) noexcept {
  return joint.damping_nms * velocity_rad_s +
         joint.friction_nm * std::tanh(velocity_rad_s / UrdfArm::kCoulombSmoothing_rad_s);
}

}  // namespace

struct UrdfArm::Kdl {
  Kdl(const KDL::Chain& chain_in, std::vector<UrdfJoint> joints_in, const KDL::Vector& gravity)
      : chain(chain_in),
        joints(std::move(joints_in)),
        gravity_m_s2(gravity),
        rne(chain, gravity),
        params(chain, gravity),
        q(chain.getNrOfJoints()),
        qd(chain.getNrOfJoints()),
        qdd(chain.getNrOfJoints()),
        out(chain.getNrOfJoints()),
        coriolis(chain.getNrOfJoints()),
        gravity_torque(chain.getNrOfJoints()),
        no_wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero()),
        mass(chain.getNrOfJoints()),
        cholesky(static_cast<Eigen::Index>(chain.getNrOfJoints())),
        rhs(static_cast<Eigen::Index>(chain.getNrOfJoints())) {}
  Kdl(const Kdl&) = delete;
  Kdl& operator=(const Kdl&) = delete;

  void load(std::span<const double> values, KDL::JntArray& into) noexcept {
    for (std::size_t j = 0; j < values.size(); ++j) into(static_cast<unsigned>(j)) = values[j];
  }

  KDL::Chain chain;  // first: the solvers below keep a reference to it
  std::vector<UrdfJoint> joints;
  KDL::Vector gravity_m_s2;
  KDL::ChainIdSolver_RNE rne;
  KDL::ChainDynParam params;
  KDL::JntArray q, qd, qdd, out, coriolis, gravity_torque;
  KDL::Wrenches no_wrenches;
  KDL::JntSpaceInertiaMatrix mass;
  Eigen::LLT<Eigen::MatrixXd> cholesky;
  Eigen::VectorXd rhs;
};

UrdfArm::UrdfArm(std::unique_ptr<Kdl> kdl) : kdl_(std::move(kdl)) {}
UrdfArm::UrdfArm(UrdfArm&&) noexcept = default;
UrdfArm& UrdfArm::operator=(UrdfArm&&) noexcept = default;
UrdfArm::~UrdfArm() = default;

UrdfArm UrdfArm::from_urdf_file(const std::string& path, const std::string& base_link, const std::string& tip_link,
                                GravityVector gravity_m_s2) {
  std::ifstream in(path);
  if (!in) throw UrdfError("cannot read URDF file '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw UrdfError("cannot read URDF file '" + path + "': " + std::strerror(errno));
  return from_urdf_string(text.str(), base_link, tip_link, gravity_m_s2, path);
}

UrdfArm UrdfArm::from_urdf_string(const std::string& urdf_xml, const std::string& base_link,
                                  const std::string& tip_link, GravityVector gravity_m_s2,
                                  const std::string& source_name) {
  if (!std::isfinite(gravity_m_s2.x) || !std::isfinite(gravity_m_s2.y) || !std::isfinite(gravity_m_s2.z))
    throw UrdfError(source_name + ": the gravity vector must be finite");
  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedUrdfdomMessages messages;
    model = urdf::parseURDF(urdf_xml);
    if (!model)
      throw UrdfError(source_name + " is not a valid URDF: " +
                      (messages.errors().empty() ? std::string("urdfdom could not parse it") : messages.errors()));
  }
  UrdfChain parsed = chain_from_urdf(*model, base_link, tip_link, source_name);
  auto kdl = std::make_unique<Kdl>(parsed.chain, std::move(parsed.joints),
                                   KDL::Vector(gravity_m_s2.x, gravity_m_s2.y, gravity_m_s2.z));
  UrdfArm arm(std::move(kdl));
  // A mass matrix that is not positive definite has no forward dynamics: a joint that moves no
  // mass or inertia about its axis, or a tensor that is not physical.
  const std::vector<double> zero(arm.dof(), 0.0);
  std::vector<double> m(arm.dof() * arm.dof());
  arm.mass_matrix(zero, m);
  arm.kdl_->cholesky.compute(arm.kdl_->mass.data);
  if (arm.kdl_->cholesky.info() != Eigen::Success)
    throw UrdfError(source_name + ": the mass matrix of the chain '" + base_link + "' → '" + tip_link +
                    "' at q = 0 is not positive definite: some joint moves no mass or inertia about its axis, or an "
                    "<inertia> is not physical");
  return arm;
}

std::size_t UrdfArm::dof() const noexcept { return kdl_->joints.size(); }
const std::vector<UrdfJoint>& UrdfArm::joints() const noexcept { return kdl_->joints; }

void UrdfArm::friction(std::span<const double> qd, std::span<double> f) const noexcept {
  for (std::size_t j = 0; j < kdl_->joints.size(); ++j) f[j] = friction_nm(kdl_->joints[j], qd[j]);
}

void UrdfArm::inverse_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> qdd,
                               std::span<double> tau) noexcept {
  Kdl& k = *kdl_;
  k.load(q, k.q);
  k.load(qd, k.qd);
  k.load(qdd, k.qdd);
  k.rne.CartToJnt(k.q, k.qd, k.qdd, k.no_wrenches, k.out);
  for (std::size_t j = 0; j < tau.size(); ++j)
    tau[j] = k.out(static_cast<unsigned>(j)) + friction_nm(k.joints[j], qd[j]);
}

void UrdfArm::gravity(std::span<const double> q, std::span<double> g) noexcept {
  Kdl& k = *kdl_;
  k.load(q, k.q);
  k.params.JntToGravity(k.q, k.gravity_torque);
  for (std::size_t j = 0; j < g.size(); ++j) g[j] = k.gravity_torque(static_cast<unsigned>(j));
}

void UrdfArm::mass_matrix(std::span<const double> q, std::span<double> m_row_major) noexcept {
  Kdl& k = *kdl_;
  k.load(q, k.q);
  k.params.JntToMass(k.q, k.mass);
  const std::size_t n = dof();
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c)
      m_row_major[r * n + c] = k.mass(static_cast<unsigned>(r), static_cast<unsigned>(c));
}

void UrdfArm::coriolis(std::span<const double> q, std::span<const double> qd, std::span<double> c) noexcept {
  Kdl& k = *kdl_;
  k.load(q, k.q);
  k.load(qd, k.qd);
  k.params.JntToCoriolis(k.q, k.qd, k.coriolis);
  for (std::size_t j = 0; j < c.size(); ++j) c[j] = k.coriolis(static_cast<unsigned>(j));
}

void UrdfArm::forward_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> tau,
                               std::span<double> qdd) noexcept {
  Kdl& k = *kdl_;
  k.load(q, k.q);
  k.load(qd, k.qd);
  k.params.JntToMass(k.q, k.mass);
  k.params.JntToCoriolis(k.q, k.qd, k.coriolis);
  k.params.JntToGravity(k.q, k.gravity_torque);
  for (std::size_t j = 0; j < qdd.size(); ++j) {
    const auto i = static_cast<unsigned>(j);
    k.rhs(static_cast<Eigen::Index>(j)) =
        tau[j] - k.coriolis(i) - k.gravity_torque(i) - friction_nm(k.joints[j], qd[j]);
  }
  k.cholesky.compute(k.mass.data);
  k.cholesky.solveInPlace(k.rhs);
  for (std::size_t j = 0; j < qdd.size(); ++j) qdd[j] = k.rhs(static_cast<Eigen::Index>(j));
}

std::unique_ptr<ArmDynamics> UrdfArm::clone() const {
  auto kdl = std::make_unique<Kdl>(kdl_->chain, kdl_->joints, kdl_->gravity_m_s2);
  return std::unique_ptr<ArmDynamics>(new UrdfArm(std::move(kdl)));
}

}  // namespace jointd
