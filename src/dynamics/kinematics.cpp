// Forward kinematics in world coordinates: joint placements, the world motion subspace of
// every velocity column (data.J, which is also the world Jacobian of each joint) and, given v,
// spatial velocities and the q̈ = 0 accelerations. Frame quantities are read from those.
#include <dbm/dynamics/kinematics.hpp>

#include <cmath>

#include "checks.hpp"

namespace dbm {

namespace {

// Rotation by angle about a unit axis (Rodrigues).
Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle);
  const Eigen::Matrix3d k = spatial::skew(axis);
  return Eigen::Matrix3d::Identity() + s * k + (1.0 - c) * (k * k);
}

// out = frame * R_axis(angle) for a coordinate axis: only two columns mix, so this costs a
// dozen multiplications instead of a matrix product.
void rotateAboutCoordinateAxis(const Eigen::Matrix3d& frame, int axis, double angle, Eigen::Matrix3d& out) {
  const double s = std::sin(angle), c = std::cos(angle);
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // R e_a = c e_a + s e_b, R e_b = -s e_a + c e_b
  out.col(axis) = frame.col(axis);
  out.col(a) = c * frame.col(a) + s * frame.col(b);
  out.col(b) = c * frame.col(b) - s * frame.col(a);
}

// data.oMi and data.J at q.
void placeJoints(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  for (int i = 1; i < model.njoints; ++i) {
    const Transform& parent = data.oMi[model.parents[i]];
    const Transform& fixed = model.joint_placements[i];
    Transform& placed = data.oMi[i];
    const int iq = model.idx_q[i], iv = model.idx_v[i];
    switch (model.joint_types[i]) {
      case JointType::Free: {
        const Eigen::Quaterniond quat(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]);
        const Transform base(quat.normalized().toRotationMatrix(), q.segment<3>(iq));
        placed = parent * (fixed * base);
        const Eigen::Matrix3d& r = placed.rotation;
        const Eigen::Vector3d& p = placed.translation;
        for (int k = 0; k < 3; ++k) {
          data.J.col(iv + k) << r.col(k), Eigen::Vector3d::Zero();
          data.J.col(iv + 3 + k) << p.cross(r.col(k)), r.col(k);
        }
        break;
      }
      case JointType::Revolute: {
        placed.translation = parent.rotation * fixed.translation + parent.translation;
        const Eigen::Matrix3d parent_rot =
            model.placement_without_rotation[i] ? parent.rotation : Eigen::Matrix3d(parent.rotation * fixed.rotation);
        const int axis = model.axis_index[i];
        if (axis >= 0)
          rotateAboutCoordinateAxis(parent_rot, axis, q[iq], placed.rotation);
        else
          placed.rotation = parent_rot * axisRotation(model.joint_axes[i], q[iq]);
        // The axis is fixed in both bodies, so its world direction needs no joint rotation.
        const Eigen::Vector3d w = axis >= 0 ? Eigen::Vector3d(parent_rot.col(axis))
                                            : Eigen::Vector3d(parent_rot * model.joint_axes[i]);
        data.J.col(iv) << placed.translation.cross(w), w;
        break;
      }
      case JointType::Prismatic: {
        placed.rotation = parent.rotation * fixed.rotation;
        const Eigen::Vector3d direction = placed.rotation * model.joint_axes[i];
        placed.translation = parent.rotation * fixed.translation + parent.translation + q[iq] * direction;
        data.J.col(iv) << direction, Eigen::Vector3d::Zero();
        break;
      }
    }
  }
}

// data.ov and data.oa (q̈ = 0, no gravity) from v; needs placeJoints first.
void propagateVelocities(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (int i = 1; i < model.njoints; ++i) {
    const int p = model.parents[i], iv = model.idx_v[i], n = model.nv_joint[i];
    const Vector6d joint_motion = data.J.middleCols(iv, n) * v.segment(iv, n);
    data.ov[i] = data.ov[p] + joint_motion;
    // d/dt of the world subspace is ov_i x S: the only acceleration q̈ = 0 leaves.
    data.oa[i] = data.oa[p] + spatial::crossMotion(data.ov[i], joint_motion);
  }
}

}  // namespace

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  detail::checkData(model, data);
  checkConfiguration(model, q);
  data.level = KinematicsLevel::None;
  placeJoints(model, data, q);
  data.level = KinematicsLevel::Positions;
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v) {
  detail::checkData(model, data);
  checkConfiguration(model, q);
  detail::checkVelocity(model, v, "v");
  data.level = KinematicsLevel::None;
  placeJoints(model, data, q);
  propagateVelocities(model, data, v);
  data.level = KinematicsLevel::Velocities;
}

Transform getFramePlacement(const Model& model, const Data& data, int frame) {
  detail::checkData(model, data);
  detail::checkFrame(model, frame);
  detail::requireLevel(data, KinematicsLevel::Positions, "getFramePlacement");
  const Frame& f = model.frames[frame];
  return data.oMi[f.joint] * f.placement;
}

Vector6d getFrameVelocity(const Model& model, const Data& data, int frame, Reference reference) {
  const Transform placement = getFramePlacement(model, data, frame);
  detail::requireLevel(data, KinematicsLevel::Velocities, "getFrameVelocity");
  const Vector6d& body = data.ov[model.frames[frame].joint];
  Vector6d out;
  out.head<3>() = body.head<3>() + body.tail<3>().cross(placement.translation);
  out.tail<3>() = body.tail<3>();
  if (reference == Reference::Local) {
    out.head<3>() = placement.rotation.transpose() * out.head<3>();
    out.tail<3>() = placement.rotation.transpose() * out.tail<3>();
  }
  return out;
}

void getFrameJacobian(const Model& model, const Data& data, int frame, Reference reference,
                      Eigen::Ref<Eigen::MatrixXd> J) {
  const Transform placement = getFramePlacement(model, data, frame);
  detail::requireShape(J, 6, model.nv, "J");
  J.setZero();
  const Eigen::Vector3d& origin = placement.translation;
  const Eigen::Matrix3d rt = placement.rotation.transpose();
  for (int j = model.frames[frame].joint; j > 0; j = model.parents[j]) {
    for (int c = model.idx_v[j]; c < model.idx_v[j] + model.nv_joint[j]; ++c) {
      const Eigen::Vector3d w = data.J.col(c).tail<3>();
      const Eigen::Vector3d linear = data.J.col(c).head<3>() + w.cross(origin);
      if (reference == Reference::WorldAligned) {
        J.col(c).head<3>() = linear;
        J.col(c).tail<3>() = w;
      } else {
        J.col(c).head<3>() = rt * linear;
        J.col(c).tail<3>() = rt * w;
      }
    }
  }
}

Vector6d getFrameAccelerationBias(const Model& model, const Data& data, int frame, Reference reference) {
  const Transform placement = getFramePlacement(model, data, frame);
  detail::requireLevel(data, KinematicsLevel::Velocities, "getFrameAccelerationBias");
  const int joint = model.frames[frame].joint;
  const Vector6d& vel = data.ov[joint];
  const Vector6d& acc = data.oa[joint];
  const Eigen::Vector3d& p = placement.translation;
  const Eigen::Vector3d w = vel.tail<3>();
  const Eigen::Vector3d point_velocity = vel.head<3>() + w.cross(p);
  Vector6d out;
  // Acceleration of a body-fixed point from the spatial acceleration at the world origin.
  out.head<3>() = acc.head<3>() + acc.tail<3>().cross(p) + w.cross(point_velocity);
  out.tail<3>() = acc.tail<3>();
  if (reference == Reference::Local) {
    out.head<3>() = placement.rotation.transpose() * out.head<3>();
    out.tail<3>() = placement.rotation.transpose() * out.tail<3>();
  }
  return out;
}

}  // namespace dbm
