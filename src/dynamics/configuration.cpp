// Configuration-space operations. The free joint moves on SE(3): integration composes the
// current placement with the exponential of the (base-frame) twist, difference takes the
// logarithm of the relative placement. The other joints are plain vector spaces.
#include <dbm/dynamics/configuration.hpp>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "../common/validate.hpp"
#include "checks.hpp"

namespace dbm {

using detail::fail;
using detail::show;

namespace {

constexpr double kQuaternionTolerance = 1e-6;

Eigen::Quaterniond quaternionAt(const Eigen::Ref<const Eigen::VectorXd>& q, int iq) {
  return Eigen::Quaterniond(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]);
}

// V(w) and its inverse: the matrices linking a twist's linear part to the translation of its
// exponential, p = V(w) v. Series expansions near zero rotation keep them accurate.
Eigen::Matrix3d twistTranslationMatrix(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm(), t = std::sqrt(t2);
  const Eigen::Matrix3d k = spatial::skew(w);
  double a, b;  // (1 - cos t) / t^2, (t - sin t) / t^3
  if (t < 1e-4) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() + a * k + b * (k * k);
}

Eigen::Matrix3d inverseTwistTranslationMatrix(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm(), t = std::sqrt(t2);
  const Eigen::Matrix3d k = spatial::skew(w);
  double c;  // (1 - t sin t / (2 (1 - cos t))) / t^2
  if (t < 1e-4)
    c = 1.0 / 12.0 + t2 / 720.0;
  else
    c = (1.0 - t * std::sin(t) / (2.0 * (1.0 - std::cos(t)))) / t2;
  return Eigen::Matrix3d::Identity() - 0.5 * k + c * (k * k);
}

Eigen::Quaterniond rotationExponential(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const double half = 0.5 * t;
  const double s = t < 1e-8 ? 0.5 - t * t / 48.0 : std::sin(half) / t;  // sin(t/2)/t
  return Eigen::Quaterniond(std::cos(half), s * w.x(), s * w.y(), s * w.z());
}

Eigen::Vector3d rotationLogarithm(Eigen::Quaterniond quat) {
  if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();  // the shorter way round
  const Eigen::Vector3d xyz = quat.vec();
  const double s = xyz.norm();
  const double angle = 2.0 * std::atan2(s, quat.w());
  if (s < 1e-12) return 2.0 * xyz / quat.w();
  return angle / s * xyz;
}

}  // namespace

void checkConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const char* name) {
  if (q.size() != model.nq)
    fail(std::string(name) + " must have size nq = " + show(model.nq) + ", got " + show(q.size()));
  detail::requireFinite(q, name);
  for (int i = 1; i < model.njoints; ++i) {
    if (model.joint_types[i] != JointType::Free) continue;
    const double norm = q.segment<4>(model.idx_q[i] + 3).norm();
    if (std::abs(norm - 1.0) > kQuaternionTolerance)
      fail(std::string(name) + ": quaternion of joint '" + model.joint_names[i] + "' (entries " +
           show(model.idx_q[i] + 3) + ".." + show(model.idx_q[i] + 6) + ", x y z w) must have unit norm, got norm " +
           show(norm));
  }
}

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> q_out) {
  checkConfiguration(model, q);
  detail::checkVelocity(model, v, "v");
  if (q_out.size() != model.nq) fail("q_out must have size nq = " + show(model.nq) + ", got " + show(q_out.size()));
  for (int i = 1; i < model.njoints; ++i) {
    const int iq = model.idx_q[i], iv = model.idx_v[i];
    if (model.joint_types[i] != JointType::Free) {
      q_out[iq] = q[iq] + v[iv];
      continue;
    }
    const Eigen::Quaterniond rotation = quaternionAt(q, iq).normalized();
    const Eigen::Vector3d linear = v.segment<3>(iv), angular = v.segment<3>(iv + 3);
    const Eigen::Vector3d position = q.segment<3>(iq) + rotation * (twistTranslationMatrix(angular) * linear);
    const Eigen::Quaterniond moved = (rotation * rotationExponential(angular)).normalized();
    q_out.segment<3>(iq) = position;
    q_out.segment<4>(iq + 3) << moved.x(), moved.y(), moved.z(), moved.w();
  }
}

Eigen::VectorXd integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v) {
  Eigen::VectorXd out(model.nq);
  integrate(model, q, v, out);
  return out;
}

void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> v_out) {
  checkConfiguration(model, q0, "q0");
  checkConfiguration(model, q1, "q1");
  if (v_out.size() != model.nv) fail("v_out must have size nv = " + show(model.nv) + ", got " + show(v_out.size()));
  for (int i = 1; i < model.njoints; ++i) {
    const int iq = model.idx_q[i], iv = model.idx_v[i];
    if (model.joint_types[i] != JointType::Free) {
      v_out[iv] = q1[iq] - q0[iq];
      continue;
    }
    const Eigen::Quaterniond r0 = quaternionAt(q0, iq).normalized(), r1 = quaternionAt(q1, iq).normalized();
    const Eigen::Vector3d angular = rotationLogarithm(r0.conjugate() * r1);
    const Eigen::Vector3d relative_position = r0.conjugate() * (q1.segment<3>(iq) - q0.segment<3>(iq));
    v_out.segment<3>(iv) = inverseTwistTranslationMatrix(angular) * relative_position;
    v_out.segment<3>(iv + 3) = angular;
  }
}

Eigen::VectorXd difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                           const Eigen::Ref<const Eigen::VectorXd>& q1) {
  Eigen::VectorXd out(model.nv);
  difference(model, q0, q1, out);
  return out;
}

Eigen::VectorXd neutralConfiguration(const Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
  for (int i = 1; i < model.njoints; ++i) {
    const int iq = model.idx_q[i];
    if (model.joint_types[i] == JointType::Free)
      q[iq + 6] = 1.0;
    else
      q[iq] = std::min(std::max(0.0, model.lower_position_limit[iq]), model.upper_position_limit[iq]);
  }
  return q;
}

Eigen::VectorXd randomConfiguration(const Model& model, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  Eigen::VectorXd q(model.nq);
  for (int i = 1; i < model.njoints; ++i) {
    const int iq = model.idx_q[i];
    if (model.joint_types[i] == JointType::Free) {
      for (int k = 0; k < 3; ++k) q[iq + k] = -1.0 + 2.0 * unit(engine);
      Eigen::Vector4d quat;
      do {  // a normalised 4-D Gaussian is uniform on the rotations
        for (int k = 0; k < 4; ++k) quat[k] = gaussian(engine);
      } while (quat.norm() < 1e-6);
      q.segment<4>(iq + 3) = quat.normalized();
      continue;
    }
    double lower = model.lower_position_limit[iq], upper = model.upper_position_limit[iq];
    if (!std::isfinite(lower)) lower = std::isfinite(upper) ? upper - 2.0 * M_PI : -M_PI;
    if (!std::isfinite(upper)) upper = lower + 2.0 * M_PI;
    q[iq] = lower + (upper - lower) * unit(engine);
  }
  return q;
}

}  // namespace dbm
