// URDF to KDL, the project's own (Debian's kdl_parser depends on ROS 1): urdfdom parses the
// model, TinyXML (which urdfdom uses) gives the line of each element for the error messages, and
// the chain between the two links becomes one KDL segment per URDF joint.

#include "chain/chain_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "chain/chain_model_impl.hpp"

namespace servoflow::chain {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

// Where each <link> and <joint> element starts, for "file:line:col: joint 'x': ...".
class ElementLines {
 public:
  ElementLines(const TiXmlDocument& doc, std::string source) : source_(std::move(source)) {
    const TiXmlElement* robot = doc.RootElement();
    if (!robot) return;
    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const char* name = e->Attribute("name");
      if (name) where_[std::string(e->Value()) + ":" + name] = {e->Row(), e->Column()};
    }
  }
  // "file:line:col: <kind> 'name'" (or "file: <kind> 'name'" if the element is not found).
  std::string at(const std::string& kind, const std::string& name) const {
    auto it = where_.find(kind + ":" + name);
    std::string s = source_;
    if (it != where_.end())
      s += ":" + std::to_string(it->second.first) + ":" + std::to_string(it->second.second);
    return s + ": " + kind + " '" + name + "'";
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::string, std::pair<int, int>> where_;
};

// urdfdom reports why it rejects a model through console_bridge; collect it for the exception.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  // console_bridge's handler is process-wide: serialise the swap.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CaptureLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string why = capture.text();
    if (!exception.empty()) why += (why.empty() ? "" : "; ") + exception;
    fail(source + ": not a valid URDF: " + (why.empty() ? "urdfdom gave no reason" : why));
  }
  return model;
}

Eigen::Vector3d to_eigen(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

Eigen::Quaterniond to_eigen(const urdf::Rotation& r) { return Eigen::Quaterniond(r.w, r.x, r.y, r.z); }

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// The URDF gives the inertia about the centre of mass in the inertial frame (origin xyz, rpy in
// the link frame); KDL wants it about the centre of mass in the link frame: I_link = R I Rᵀ.
KDL::RigidBodyInertia inertia_of(const urdf::Link& link, const ElementLines& lines) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  if (!(in.mass >= 0.0) || !std::isfinite(in.mass))
    fail(lines.at("link", link.name) + ": <mass> must be finite and >= 0, got " + std::to_string(in.mass));
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!i.allFinite()) fail(lines.at("link", link.name) + ": <inertia> has a non-finite entry");
  // A physical inertia is positive semi-definite and its principal moments obey the triangle
  // inequality (each at most the sum of the other two).
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(i).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, p.cwiseAbs().maxCoeff());
  if (p.minCoeff() < -tol || p(0) + p(1) < p(2) - tol)
    fail(lines.at("link", link.name) + ": <inertia> is not a physical inertia (principal moments " +
         std::to_string(p(0)) + ", " + std::to_string(p(1)) + ", " + std::to_string(p(2)) +
         " kg*m^2: each must be >= 0 and at most the sum of the other two)");
  const Eigen::Matrix3d r = to_eigen(in.origin.rotation).normalized().toRotationMatrix();
  const Eigen::Matrix3d il = r * i * r.transpose();
  const Eigen::Vector3d c = to_eigen(in.origin.position);
  return KDL::RigidBodyInertia(in.mass, KDL::Vector(c.x(), c.y(), c.z()),
                               KDL::RotationalInertia(il(0, 0), il(1, 1), il(2, 2), il(0, 1), il(0, 2), il(1, 2)));
}

// The joints from base_link down to tip_link, in that order.
std::vector<urdf::JointConstSharedPtr> path_between(const urdf::ModelInterface& model, const std::string& base,
                                                    const std::string& tip, const ElementLines& lines) {
  auto names = [&] {
    std::string s;
    for (const auto& [name, link] : model.links_) s += (s.empty() ? "" : ", ") + name;
    return s;
  };
  if (!model.getLink(base)) fail(lines.source() + ": no link '" + base + "' (the base link; links: " + names() + ")");
  if (!model.getLink(tip)) fail(lines.source() + ": no link '" + tip + "' (the tip link; links: " + names() + ")");
  std::vector<urdf::JointConstSharedPtr> path;
  std::string walked = tip;
  for (urdf::LinkConstSharedPtr l = model.getLink(tip); l->name != base;) {
    if (!l->parent_joint) {
      fail(lines.source() + ": link '" + base + "' is not an ancestor of link '" + tip +
           "', so there is no chain between them (from the tip up: " + walked + ")");
    }
    path.push_back(l->parent_joint);
    l = model.getLink(l->parent_joint->parent_link_name);
    walked += " <- " + l->name;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// KDL segment for one URDF joint and its child link; appends a ChainJoint if it moves.
KDL::Segment segment_of(const urdf::ModelInterface& model, const urdf::Joint& j, const ElementLines& lines,
                        std::vector<ChainJoint>& joints) {
  const KDL::Frame origin = to_kdl(j.parent_to_joint_origin_transform);
  const urdf::Link& child = *model.getLink(j.child_link_name);
  const KDL::RigidBodyInertia inertia = inertia_of(child, lines);
  if (j.type == urdf::Joint::FIXED) return KDL::Segment(child.name, KDL::Joint(j.name, KDL::Joint::None), origin, inertia);
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC)
    fail(lines.at("joint", j.name) + ": type " + (j.type == urdf::Joint::FLOATING ? "floating" : j.type == urdf::Joint::PLANAR ? "planar" : "unknown") +
         " cannot be part of a serial chain (revolute, continuous, prismatic or fixed)");
  if (j.mimic) fail(lines.at("joint", j.name) + ": <mimic> joints are not supported in a chain");
  Eigen::Vector3d axis = to_eigen(j.axis);
  if (!(axis.norm() > 1e-12) || !axis.allFinite()) fail(lines.at("joint", j.name) + ": <axis> must be a non-zero vector");
  axis.normalize();
  ChainJoint cj;
  cj.name = j.name;
  cj.type = j.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic
            : j.type == urdf::Joint::CONTINUOUS ? JointType::kContinuous
                                                : JointType::kRevolute;
  cj.parent_link = j.parent_link_name;
  cj.child_link = j.child_link_name;
  cj.axis = axis;
  if (j.limits) {
    cj.max_velocity = j.limits->velocity;
    cj.max_effort = j.limits->effort;
    if (cj.type != JointType::kContinuous) {
      cj.has_position_limits = true;
      cj.lower = j.limits->lower;
      cj.upper = j.limits->upper;
      if (!(cj.lower <= cj.upper))
        fail(lines.at("joint", j.name) + ": <limit> lower " + std::to_string(cj.lower) + " is above upper " +
             std::to_string(cj.upper));
    }
  }
  joints.push_back(cj);
  const KDL::Vector axis_in_parent = origin.M * KDL::Vector(axis.x(), axis.y(), axis.z());
  const KDL::Joint::JointType type = cj.type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
  return KDL::Segment(child.name, KDL::Joint(j.name, origin.p, axis_in_parent, type), origin, inertia);
}

}  // namespace

ChainModel ChainModel::from_urdf_file(const std::string& path, const std::string& base_link,
                                      const std::string& tip_link) {
  std::ifstream in(path);
  if (!in) fail("cannot read URDF file '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return from_urdf_string(text.str(), path, base_link, tip_link);
}

ChainModel ChainModel::from_urdf_string(const std::string& xml, const std::string& source,
                                        const std::string& base_link, const std::string& tip_link) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    fail(source + ":" + std::to_string(doc.ErrorRow()) + ":" + std::to_string(doc.ErrorCol()) +
         ": malformed XML: " + doc.ErrorDesc());
  }
  const ElementLines lines(doc, source);
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(xml, source);

  auto impl = std::make_shared<ChainModelImpl>();
  impl->source = source;
  impl->robot_name = model->getName();
  impl->base_link = base_link;
  impl->tip_link = tip_link;
  for (const auto& [name, joint] : model->joints_) impl->urdf_joints.push_back(name);
  for (const auto& j : path_between(*model, base_link, tip_link, lines)) {
    impl->chain.addSegment(segment_of(*model, *j, lines, impl->joints));
    impl->moving_mass += impl->chain.segments.back().getInertia().getMass();
  }
  if (impl->joints.empty())
    fail(source + ": the chain from '" + base_link + "' to '" + tip_link + "' has no moving joint");
  return ChainModel(std::move(impl));
}

int ChainModel::dof() const { return static_cast<int>(impl_->joints.size()); }
const std::vector<ChainJoint>& ChainModel::joints() const { return impl_->joints; }
const std::vector<std::string>& ChainModel::urdf_joints() const { return impl_->urdf_joints; }
const std::string& ChainModel::source() const { return impl_->source; }
const std::string& ChainModel::robot_name() const { return impl_->robot_name; }
const std::string& ChainModel::base_link() const { return impl_->base_link; }
const std::string& ChainModel::tip_link() const { return impl_->tip_link; }
double ChainModel::moving_mass() const { return impl_->moving_mass; }

int ChainModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->joints.size(); ++i)
    if (impl_->joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string joint_list(const ChainModel& model) {
  std::string s;
  for (const auto& j : model.joints()) s += (s.empty() ? "" : ", ") + j.name;
  return s;
}

}  // namespace servoflow::chain
