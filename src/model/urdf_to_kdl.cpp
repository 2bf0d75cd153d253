#include "model/urdf_to_kdl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

namespace jointd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }
KDL::Rotation to_kdl(const urdf::Rotation& r) { return KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w); }
KDL::Frame to_kdl(const urdf::Pose& p) { return KDL::Frame(to_kdl(p.rotation), to_kdl(p.position)); }

std::string link_names(const urdf::ModelInterface& model) {
  std::vector<std::string> names;
  for (const auto& [name, link] : model.links_) names.push_back(name);
  std::sort(names.begin(), names.end());
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

urdf::LinkConstSharedPtr find_link(const urdf::ModelInterface& model, const std::string& name, const char* role,
                                   const std::string& source) {
  urdf::LinkConstSharedPtr link = model.getLink(name);
  if (!link)
    throw UrdfError(source + ": " + role + " '" + name + "' is no link of robot '" + model.getName() +
                    "' (its links: " + link_names(model) + ")");
  return link;
}

KDL::RigidBodyInertia to_kdl(const urdf::Inertial* inertial, const std::string& link, const std::string& source) {
  if (inertial == nullptr) return KDL::RigidBodyInertia::Zero();
  if (!std::isfinite(inertial->mass) || inertial->mass < 0.0)
    throw UrdfError(source + ": link '" + link + "': <mass value> must be finite and >= 0 kg, got " +
                    std::to_string(inertial->mass));
  const KDL::Frame origin = to_kdl(inertial->origin);
  // URDF gives the tensor about the centre of mass in the inertial frame; KDL wants it about the
  // centre of mass in the link frame: rotate a massless body with that tensor into the link frame.
  const KDL::RotationalInertia in_inertial_frame(inertial->ixx, inertial->iyy, inertial->izz, inertial->ixy,
                                                 inertial->ixz, inertial->iyz);
  const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(), in_inertial_frame);
  return KDL::RigidBodyInertia(inertial->mass, origin.p, rotated.getRotationalInertia());
}

KDL::Joint to_kdl(const urdf::Joint& joint, const std::string& source) {
  const KDL::Frame parent_to_joint = to_kdl(joint.parent_to_joint_origin_transform);
  switch (joint.type) {
    case urdf::Joint::FIXED: return KDL::Joint(joint.name, KDL::Joint::Fixed);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: {
      const KDL::Vector axis = to_kdl(joint.axis);
      if (!(axis.Norm() > 1e-12) || !std::isfinite(axis.Norm()))
        throw UrdfError(source + ": joint '" + joint.name + "': <axis xyz> must be a non-zero finite vector");
      return KDL::Joint(joint.name, parent_to_joint.p, parent_to_joint.M * axis, KDL::Joint::RotAxis);
    }
    default:
      throw UrdfError(source + ": joint '" + joint.name + "' is " + type_name(joint.type) +
                      ": jointd drives revolute and continuous joints only (positions in rad, torques in N·m)");
  }
}

UrdfJoint driven_joint(const urdf::Joint& joint) {
  UrdfJoint out;
  out.name = joint.name;
  out.type = joint.type == urdf::Joint::CONTINUOUS ? UrdfJointType::continuous : UrdfJointType::revolute;
  out.lower_rad = -kInf;
  out.upper_rad = kInf;
  out.velocity_rad_s = kInf;
  out.effort_nm = kInf;
  if (joint.limits) {
    if (out.type == UrdfJointType::revolute) {
      out.lower_rad = joint.limits->lower;
      out.upper_rad = joint.limits->upper;
    }
    out.velocity_rad_s = joint.limits->velocity;
    out.effort_nm = joint.limits->effort;
  }
  if (joint.dynamics) {
    out.damping_nms = joint.dynamics->damping;
    out.friction_nm = joint.dynamics->friction;
  }
  return out;
}

void check_joint(const UrdfJoint& joint, const std::string& source) {
  const std::string where = source + ": joint '" + joint.name + "': ";
  if (joint.type == UrdfJointType::revolute && !(joint.lower_rad <= joint.upper_rad))
    throw UrdfError(where + "<limit lower> must be <= upper, got " + std::to_string(joint.lower_rad) + " > " +
                    std::to_string(joint.upper_rad));
  if (!(joint.velocity_rad_s > 0.0) || !(joint.effort_nm > 0.0))
    throw UrdfError(where + "<limit velocity> and <limit effort> must be > 0 (absent <limit> means unbounded), got " +
                    std::to_string(joint.velocity_rad_s) + " rad/s and " + std::to_string(joint.effort_nm) + " N·m");
  if (!std::isfinite(joint.damping_nms) || joint.damping_nms < 0.0 || !std::isfinite(joint.friction_nm) ||
      joint.friction_nm < 0.0)
    throw UrdfError(where + "<dynamics damping> and <dynamics friction> must be finite and >= 0, got " +
                    std::to_string(joint.damping_nms) + " and " + std::to_string(joint.friction_nm));
}

}  // namespace

UrdfChain chain_from_urdf(const urdf::ModelInterface& model, const std::string& base_link, const std::string& tip_link,
                          const std::string& source) {
  const urdf::LinkConstSharedPtr base = find_link(model, base_link, "base_link", source);
  urdf::LinkConstSharedPtr link = find_link(model, tip_link, "tip_link", source);

  // From the tip up to the base, then reversed: the chain runs base to tip.
  std::vector<urdf::LinkConstSharedPtr> path;
  while (link && link != base) {
    path.push_back(link);
    link = link->getParent();
  }
  if (!link)
    throw UrdfError(source + ": tip_link '" + tip_link + "' is not below base_link '" + base_link + "' in robot '" +
                    model.getName() + "' (root link: '" + model.getRoot()->name + "')");
  std::reverse(path.begin(), path.end());

  UrdfChain out;
  for (const urdf::LinkConstSharedPtr& child : path) {
    const urdf::Joint& joint = *child->parent_joint;
    const KDL::Joint kdl_joint = to_kdl(joint, source);
    out.chain.addSegment(KDL::Segment(child->name, kdl_joint, to_kdl(joint.parent_to_joint_origin_transform),
                                      to_kdl(child->inertial.get(), child->name, source)));
    if (joint.type != urdf::Joint::FIXED) {
      out.joints.push_back(driven_joint(joint));
      check_joint(out.joints.back(), source);
    }
  }
  if (out.joints.empty())
    throw UrdfError(source + ": no revolute or continuous joint between base_link '" + base_link + "' and tip_link '" +
                    tip_link + "'");
  return out;
}

}  // namespace jointd
