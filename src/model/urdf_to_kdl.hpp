#pragma once
// URDF (urdfdom's model) → KDL::Chain from base_link to tip_link, the mapping of ROS's
// kdl_parser (treeFromUrdfModel) for one chain, without its ROS 1 dependencies
// (docs/design.md, "The arm model"):
//   joint origin (xyz rpy)      → the segment's frame relative to the parent link's frame;
//   joint axis                  → the KDL joint's axis, rotated into the parent frame;
//   revolute, continuous        → KDL::Joint::RotAxis;  fixed → KDL::Joint::Fixed (a rigid segment);
//   <inertial> origin, rotation → KDL::RigidBodyInertia in the child link's frame: the mass, the
//                                 centre of mass at the origin's xyz, the inertia tensor rotated
//                                 from the inertial frame into the link frame; no <inertial>: massless.
// Internal to jointd_arm_model (urdf_arm.cpp); not installed.

#include <memory>
#include <string>
#include <vector>

#include <urdf_model/model.h>
#include <kdl/chain.hpp>

#include "model/urdf_arm.hpp"

namespace jointd {

struct UrdfChain {
  KDL::Chain chain;
  std::vector<UrdfJoint> joints;  ///< the driven joints, in chain order
};

/// The chain from base_link down to tip_link. Throws UrdfError naming `source` and the element:
/// a link not found, tip_link not below base_link, no driven joint between them, a joint type
/// jointd does not drive, a zero axis, a negative or non-finite mass.
UrdfChain chain_from_urdf(const urdf::ModelInterface& model, const std::string& base_link, const std::string& tip_link,
                          const std::string& source);

}  // namespace jointd
