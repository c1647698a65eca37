#include "posture_problem.hpp"

#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/spatial/transform.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "../common/validate.hpp"

namespace dbm::planning::detail {

namespace {

// vee of the skew part: (A - A')/2 = [a]x gives a.
Eigen::Vector3d veeSkew(const Eigen::Matrix3d& a) {
  return 0.5 * Eigen::Vector3d(a(2, 1) - a(1, 2), a(0, 2) - a(2, 0), a(1, 0) - a(0, 1));
}

// The orientation residual log(M) of M = R_t' R_f (a rotation vector: zero only when R_f = R_t).
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& M) {
  const Eigen::AngleAxisd aa(M);
  return aa.angle() * aa.axis();
}

// d log(M)/dt = Jr(phi)^-1 R_f' w for the world angular velocity w of the frame (M-dot =
// M [R_f' w]x), with Jr^-1 = I + [phi]x / 2 + (1/t^2 - (1 + cos t) / (2 t sin t)) [phi]x^2, t = |phi|.
Eigen::Matrix3d orientationRate(const Eigen::Vector3d& phi, const Eigen::Matrix3d& frameRotation) {
  const double t = phi.norm();
  // Series near 0; at a half turn (sin t = 0) the second term's limit is 0.
  const double s = std::sin(t);
  const double c = t < 1e-4              ? 1.0 / 12.0 + t * t / 720.0
                   : std::abs(s) < 1e-12 ? 1.0 / (t * t)
                                         : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * s);
  const Eigen::Matrix3d k = spatial::skew(phi);
  return (Eigen::Matrix3d::Identity() + 0.5 * k + c * (k * k)) * frameRotation.transpose();
}

// Where a target's wrench acts, in its frame: a point contact's location, else the reference point.
Eigen::Vector3d wrenchPointInFrame(const ContactTarget& t) {
  if (t.contact.kind() == ContactKind::Point)
    return Eigen::Vector3d(t.contact.vertices()(0, 0), t.contact.vertices()(0, 1), 0.0);
  return t.contact.reference();
}

constexpr double kRotationVectorBound = 3.0;  // |w_i| <= 3 keeps |w| < 2 pi (Jr regular)

Eigen::Matrix3d baseRotation(const Eigen::VectorXd& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
}

}  // namespace

Eigen::Matrix3d rotationExp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + spatial::skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const Eigen::Matrix3d k = spatial::skew(w);
  double a, b;  // Jr = I - a [w]x + b [w]x^2
  if (t < 1e-4) {
    a = 0.5 - t * t / 24.0;
    b = 1.0 / 6.0 - t * t / 120.0;
  } else {
    a = (1.0 - std::cos(t)) / (t * t);
    b = (t - std::sin(t)) / (t * t * t);
  }
  return Eigen::Matrix3d::Identity() - a * k + b * (k * k);
}

PostureProblem::PostureProblem(const Model& model, const PostureOptions& options)
    : model_(model), options_(options), data_(model), torques_(model), stance_() {
  if (!model.floating_base || model.njoints < 2 || model.joint_types[1] != JointType::Free || model.idx_q[1] != 0 ||
      model.nq != model.nv + 1)
    dbm::detail::fail(
        "the posture generator needs a floating-base model whose only multi-DoF joint is the free joint "
        "first in q (model '" +
        model.name + "')");
  nv_ = model.nv;
  const double g = model.gravity.norm();
  if (!(g > 0.0) || !(model.total_mass > 0.0))
    dbm::detail::fail("the posture generator needs a model with mass and gravity (model '" + model.name + "')");
  weight_ = model.total_mass * g;
  gUnit_ = model.gravity / g;
}

void PostureProblem::setup(const PostureRequest& request) {
  using dbm::detail::fail;
  using dbm::detail::show;
  if (request.contacts.empty()) fail("contacts must not be empty: a posture needs at least one contact");
  validateTargets(model_, request.contacts, "contacts");
  if (request.reference.size() != 0) checkConfiguration(model_, request.reference, "reference");
  if (request.q_init.size() != 0) checkConfiguration(model_, request.q_init, "q_init");
  if (request.com_target.size() != 0) {
    if (request.com_target.size() != 3) fail("com target must have 3 entries, got " + show(request.com_target.size()));
    dbm::detail::requireFinite(request.com_target, "com target");
  }
  for (int i = 0; i < 3; ++i) {
    const double lo = request.com_lower(i), hi = request.com_upper(i);
    if (std::isnan(lo) || std::isnan(hi) || lo > hi || lo == kInf || hi == -kInf)
      fail("com box must have lower <= upper (NaN-free) on every axis, got [" + show(lo) + ", " + show(hi) +
           "] on axis " + show(i));
  }
  request_ = request;
  if (request_.reference.size() == 0) request_.reference = neutralConfiguration(model_);
  stance_ = makeStance(request_.contacts);
  w_ = stance_.wrenchSize();
  n_ = nv_ + w_;
  comTarget_ = request_.com_target.size() == 3;
  comBox_ = (request_.com_lower.array() > -kInf).any() || (request_.com_upper.array() < kInf).any();

  // Row layout.
  const int targets = static_cast<int>(request_.contacts.size());
  placementRow_.assign(static_cast<std::size_t>(targets), 0);
  frame_.assign(static_cast<std::size_t>(targets), 0);
  frameJoint_.assign(static_cast<std::size_t>(targets), 0);
  int row = 0;
  for (int k = 0; k < targets; ++k) {
    const ContactTarget& t = request_.contacts[static_cast<std::size_t>(k)];
    frame_[k] = targetFrame(model_, t.site);
    frameJoint_[k] = model_.frames[static_cast<std::size_t>(frame_[k])].joint;
    placementRow_[k] = row;
    row += t.contact.kind() == ContactKind::Point ? 3 : 6;
  }
  placementRows_ = row;
  comRow_ = row;
  if (comBox_) row += 3;
  torqueRow_ = row;
  torqueColumns_.clear();
  for (int c = 6; c < nv_; ++c)
    if (std::isfinite(model_.effort_limit(c))) torqueColumns_.push_back(c);
  row += static_cast<int>(torqueColumns_.size());
  balanceRow_ = row;
  row += 6;
  equalityRow_ = row;
  row += stance_.equalityCount();
  inequalityRow_ = row;
  row += stance_.inequalityCount();
  m_ = row;

  stance_.compositeMatrix(zbar_, ebar_);
  g0_ = stance_.contactMatrix(Eigen::Vector3d::Zero());

  // Structure, and the constant part of the Jacobian.
  structure_.clear();
  auto related = [&](int i, int j) { return torques_.supports(j, i) || torques_.supports(i, j); };
  std::vector<int> jointOfColumn(static_cast<std::size_t>(nv_));
  for (int i = 1; i < model_.njoints; ++i)
    for (int c = model_.idx_v[i]; c < model_.idx_v[i] + model_.nv_joint[i]; ++c) jointOfColumn[c] = i;
  for (int k = 0; k < targets; ++k) {
    const int rows = request_.contacts[static_cast<std::size_t>(k)].contact.kind() == ContactKind::Point ? 3 : 6;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < nv_; ++c)
        if (torques_.supports(jointOfColumn[c], frameJoint_[k])) structure_.emplace_back(placementRow_[k] + r, c);
  }
  if (comBox_)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < nv_; ++c) structure_.emplace_back(comRow_ + r, c);
  for (std::size_t t = 0; t < torqueColumns_.size(); ++t) {
    const int r = torqueRow_ + static_cast<int>(t), i = jointOfColumn[torqueColumns_[t]];
    for (int c = 0; c < nv_; ++c)
      if (related(i, jointOfColumn[c])) structure_.emplace_back(r, c);
    for (int k = 0; k < targets; ++k) {
      if (!torques_.supports(i, frameJoint_[k])) continue;
      const StanceRows s = stance_.rowRange(k);
      for (int e = 0; e < s.wrench_size; ++e) structure_.emplace_back(r, nv_ + s.wrench_offset + e);
    }
  }
  for (int r = 0; r < 6; ++r) {
    if (r >= 3)
      for (int c = 0; c < nv_; ++c) structure_.emplace_back(balanceRow_ + r, c);
    for (int e = 0; e < w_; ++e) structure_.emplace_back(balanceRow_ + r, nv_ + e);
  }
  for (int k = 0; k < targets; ++k) {
    const StanceRows s = stance_.rowRange(k);
    for (int r = 0; r < s.equality_count; ++r)
      for (int e = 0; e < s.wrench_size; ++e)
        structure_.emplace_back(equalityRow_ + s.equality_offset + r, nv_ + s.wrench_offset + e);
    for (int r = 0; r < s.inequality_count; ++r)
      for (int e = 0; e < s.wrench_size; ++e)
        structure_.emplace_back(inequalityRow_ + s.inequality_offset + r, nv_ + s.wrench_offset + e);
  }
  // A torque cost's square couples any two joints below a joint of finite effort; the groups
  // below assume that two such joints are related, i.e. that every subtree is a chain.
  groupedHessian_ = true;
  if (options_.torque_weight > 0.0)
    for (int c : torqueColumns_)
      for (int a = 1; a < model_.njoints && groupedHessian_; ++a)
        for (int b = a + 1; b < model_.njoints && groupedHessian_; ++b)
          if (torques_.supports(jointOfColumn[c], a) && torques_.supports(jointOfColumn[c], b) && !related(a, b))
            groupedHessian_ = false;
  // Hessian groups: greedy colouring of the joint columns; two conflict when some joint column
  // is related to both (then a row would hold both columns' entries).
  hessianRows_.assign(static_cast<std::size_t>(nv_), {});
  for (int j = 6; j < nv_; ++j) {
    auto& rows = hessianRows_[static_cast<std::size_t>(j)];
    for (int r = 6; r < nv_; ++r)
      if (related(jointOfColumn[r], jointOfColumn[j])) rows.push_back(r);
    for (int k = 0; k < targets; ++k) {
      if (!torques_.supports(jointOfColumn[j], frameJoint_[k])) continue;
      const StanceRows s = stance_.rowRange(k);
      for (int e = 0; e < s.wrench_size; ++e) rows.push_back(nv_ + s.wrench_offset + e);
    }
  }
  hessianGroups_.clear();
  std::vector<std::vector<char>> touched;  // per group: the joint rows its columns reach
  for (int j = 6; j < nv_; ++j) {
    const auto& rows = hessianRows_[static_cast<std::size_t>(j)];
    std::size_t g = 0;
    for (; g < hessianGroups_.size(); ++g) {
      bool free = true;
      for (int r : rows) free = free && (r >= nv_ || !touched[g][static_cast<std::size_t>(r)]);
      if (free) break;
    }
    if (g == hessianGroups_.size()) {
      hessianGroups_.emplace_back();
      touched.emplace_back(static_cast<std::size_t>(nv_), 0);
    }
    hessianGroups_[g].push_back(j);
    for (int r : rows)
      if (r < nv_) touched[g][static_cast<std::size_t>(r)] = 1;
  }

  jac_.setZero(m_, n_);
  jac_.block(balanceRow_, nv_, 6, w_) = g0_;
  if (stance_.equalityCount() > 0) jac_.block(equalityRow_, nv_, stance_.equalityCount(), w_) = ebar_;
  jac_.block(inequalityRow_, nv_, stance_.inequalityCount(), w_) = zbar_;

  // Workspaces.
  q_.resize(model_.nq);
  g_.resize(m_);
  x_.resize(n_);
  frameJ_.resize(6 * targets, nv_);
  loads_.assign(static_cast<std::size_t>(targets), WrenchLoad{});
  placements_.assign(static_cast<std::size_t>(targets), Transform());
  base_.resize(m_, 3);
  cached_ = false;
  cachedKinematics_ = false;

  // Reference and starting point.
  referenceRotation_ = baseRotation(request_.reference);
  referenceJoints_ = request_.reference.tail(model_.nq - 7);
  Eigen::VectorXd start = request_.q_init;
  if (start.size() == 0) start = referenceOnTargets();
  rotation0_ = baseRotation(start);
  x0_.setZero(n_);
  x0_.head<3>() = start.head<3>();
  for (int c = 6; c < nv_; ++c)
    x0_(c) = std::min(std::max(start(c + 1), model_.lower_position_limit(c + 1)), model_.upper_position_limit(c + 1));
  for (int k = 0; k < targets; ++k) x0_.segment<3>(nv_ + stance_.rowRange(k).wrench_offset) = -gUnit_ / targets;
  placeOnTargets(x0_);
  balancedWrenches(x0_);
}

void PostureProblem::placeOnTargets(Eigen::VectorXd& x) {
  // Damped Gauss-Newton on the placement residuals alone: the smallest change of the posture
  // that puts the contacts on their targets, joints kept inside their limits. A start that
  // already makes the contacts lets Ipopt spend its iterations on balance and cost.
  const int rows = placementRows_;
  for (int iteration = 0; iteration < 20; ++iteration) {
    evaluateKinematics(x);
    evaluate(x);
    const Eigen::VectorXd r = g_.head(rows);
    if (r.lpNorm<Eigen::Infinity>() < 1e-10) break;
    const Eigen::MatrixXd A = jac_.topLeftCorner(rows, nv_);
    const Eigen::MatrixXd AAt = A * A.transpose() + 1e-6 * Eigen::MatrixXd::Identity(rows, rows);
    Eigen::VectorXd step = -A.transpose() * AAt.ldlt().solve(r);
    const double longest = step.cwiseAbs().maxCoeff();
    if (longest > 0.5) step *= 0.5 / longest;  // small steps: the linearisation is local
    x.head(nv_) += step;
    x.segment<3>(3) = x.segment<3>(3).cwiseMax(-kRotationVectorBound).cwiseMin(kRotationVectorBound);
    for (int c = 6; c < nv_; ++c)
      x(c) = std::min(std::max(x(c), model_.lower_position_limit(c + 1)), model_.upper_position_limit(c + 1));
  }
}

void PostureProblem::balancedWrenches(Eigen::VectorXd& x) {
  // The wrenches of check_motion's margin LP at the start's CoM: balanced and as deep inside the
  // DBM as they can be, an interior start for the force variables (kept as is when infeasible).
  evaluateKinematics(x);
  MotionDemand demand;
  demand.mass = model_.total_mass;
  demand.com = com_;
  demand.gravity = model_.gravity;
  const MotionCheck check = checkMotion(stance_, demand);
  if (check.feasible) x.tail(w_) = check.wrenches / weight_;
}

Eigen::VectorXd PostureProblem::referenceOnTargets() {
  // The reference turned about the vertical so that its sole (line/surface) frames head where
  // their targets do, and moved so that its contact points sit, on average, on the targets'.
  Eigen::VectorXd start = request_.reference;
  forwardKinematics(model_, data_, start);
  Eigen::Vector3d fromMean = Eigen::Vector3d::Zero(), toMean = Eigen::Vector3d::Zero();
  Eigen::Vector2d heading = Eigen::Vector2d::Zero();
  const int targets = static_cast<int>(request_.contacts.size());
  for (int k = 0; k < targets; ++k) {
    const ContactTarget& t = request_.contacts[static_cast<std::size_t>(k)];
    const Transform placement = getFramePlacement(model_, data_, frame_[k]);
    fromMean += placement.act(wrenchPointInFrame(t)) / targets;
    toMean += t.referencePoint() / targets;
    if (t.contact.kind() == ContactKind::Point) continue;
    const Eigen::Vector3d a = placement.rotation.col(0), b = t.rotation.col(0);
    const double weight = a.head<2>().norm() * b.head<2>().norm();
    if (weight < 1e-6) continue;
    const double turn = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
    heading += weight * Eigen::Vector2d(std::cos(turn), std::sin(turn));
  }
  const double yaw = heading.norm() > 1e-9 ? std::atan2(heading.y(), heading.x()) : 0.0;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  start.head<3>() = turn * (start.head<3>() - fromMean) + toMean;
  start.segment<4>(3) = Eigen::Quaterniond(turn * baseRotation(start)).normalized().coeffs();
  return start;
}

void PostureProblem::bounds(Eigen::Ref<Eigen::VectorXd> x_lower, Eigen::Ref<Eigen::VectorXd> x_upper,
                            Eigen::Ref<Eigen::VectorXd> g_lower, Eigen::Ref<Eigen::VectorXd> g_upper) const {
  x_lower.setConstant(-kInf);
  x_upper.setConstant(kInf);
  x_lower.segment<3>(3).setConstant(-kRotationVectorBound);
  x_upper.segment<3>(3).setConstant(kRotationVectorBound);
  for (int c = 6; c < nv_; ++c) {
    const double lower = model_.lower_position_limit(c + 1), upper = model_.upper_position_limit(c + 1);
    const double margin = std::min(options_.joint_limit_margin, 0.5 * (upper - lower));
    x_lower(c) = lower + margin;
    x_upper(c) = upper - margin;
  }
  g_lower.setZero();
  g_upper.setZero();
  if (comBox_) {
    g_lower.segment<3>(comRow_) = request_.com_lower;
    g_upper.segment<3>(comRow_) = request_.com_upper;
  }
  const int nt = static_cast<int>(torqueColumns_.size());
  g_lower.segment(torqueRow_, nt).setConstant(-1.0);
  g_upper.segment(torqueRow_, nt).setConstant(1.0);
  const int nz = stance_.inequalityCount();
  g_lower.segment(inequalityRow_, nz).setConstant(options_.min_margin / weight_);
  g_upper.segment(inequalityRow_, nz).setConstant(kInf);
}

void PostureProblem::configurationInto(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& q) const {
  q.resize(model_.nq);
  q.head<3>() = x.head<3>();
  const Eigen::Quaterniond quat(rotation0_ * rotationExp(x.segment<3>(3)));
  q.segment<4>(3) = quat.normalized().coeffs();  // x y z w
  q.tail(nv_ - 6) = x.segment(6, nv_ - 6);
}

Eigen::VectorXd PostureProblem::configuration(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd q;
  configurationInto(x, q);
  return q;
}

Eigen::VectorXd PostureProblem::wrenches(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return weight_ * x.tail(w_);
}

void PostureProblem::evaluateKinematics(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (cachedKinematics_ && x == xk_) return;
  cachedKinematics_ = false;
  cached_ = false;
  xk_ = x;
  configurationInto(x, q_);
  forwardKinematics(model_, data_, q_);
  computeCenterOfMass(model_, data_);
  com_ = data_.com;
  rotation_ = rotation0_ * rotationExp(x.segment<3>(3));
  jr_ = rightJacobian(x.segment<3>(3));
  const auto f = x.tail(w_);
  for (std::size_t k = 0; k < request_.contacts.size(); ++k) {
    const ContactTarget& t = request_.contacts[k];
    const StanceRows s = stance_.rowRange(static_cast<int>(k));
    placements_[k] = getFramePlacement(model_, data_, frame_[k]);
    auto J = frameJ_.middleRows(6 * static_cast<Eigen::Index>(k), 6);
    getFrameJacobian(model_, data_, frame_[k], Reference::WorldAligned, J);
    const bool point = t.contact.kind() == ContactKind::Point;
    const Eigen::Vector3d offset = placements_[k].rotation * wrenchPointInFrame(t);
    // The Jacobian of the point the wrench acts at (the frame origin moved by offset).
    if (offset.squaredNorm() > 0.0) J.topRows<3>() -= spatial::skew(offset) * J.bottomRows<3>();
    WrenchLoad& load = loads_[k];
    load.joint = frameJoint_[k];
    load.point = placements_[k].translation + offset;
    load.force = weight_ * f.segment<3>(s.wrench_offset);
    load.moment = point ? Eigen::Vector3d::Zero() : Eigen::Vector3d(weight_ * f.segment<3>(s.wrench_offset + 3));
  }
  torques_.compute(model_, data_, loads_, tau_, jcom_);
  cachedKinematics_ = true;
}

void PostureProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) {
  evaluateKinematics(x);
  if (cached_ && x == x_) return;
  x_ = x;
  torques_.derivative(model_, data_, dtau_);
  const auto f = x.tail(w_);
  const int targets = static_cast<int>(request_.contacts.size());
  for (int k = 0; k < targets; ++k) {
    const ContactTarget& t = request_.contacts[static_cast<std::size_t>(k)];
    const Transform& placement = placements_[static_cast<std::size_t>(k)];
    const auto J = frameJ_.middleRows(6 * k, 6);
    const int r = placementRow_[k];
    if (t.contact.kind() == ContactKind::Point) {
      g_.segment<3>(r) = loads_[static_cast<std::size_t>(k)].point - t.referencePoint();
      jac_.block(r, 0, 3, nv_) = J.topRows<3>();
    } else {
      const Eigen::Vector3d offset = placement.rotation * wrenchPointInFrame(t);
      g_.segment<3>(r) = placement.translation - t.position;
      const Eigen::Vector3d phi = rotationLog(t.rotation.transpose() * placement.rotation);
      g_.segment<3>(r + 3) = phi;
      // The origin's own Jacobian (offset undone) for the position rows.
      jac_.block(r, 0, 3, nv_) = J.topRows<3>() + spatial::skew(offset) * J.bottomRows<3>();
      jac_.block(r + 3, 0, 3, nv_) = orientationRate(phi, placement.rotation) * J.bottomRows<3>();
    }
  }
  if (comBox_) {
    g_.segment<3>(comRow_) = com_;
    jac_.block(comRow_, 0, 3, nv_) = jcom_;
  }
  for (std::size_t t = 0; t < torqueColumns_.size(); ++t) {
    const int r = torqueRow_ + static_cast<int>(t), c = torqueColumns_[t];
    const double scale = 1.0 / model_.effort_limit(c);
    g_(r) = scale * tau_(c);
    jac_.row(r).head(nv_) = scale * dtau_.row(c);
    for (int k = 0; k < targets; ++k) {
      const StanceRows s = stance_.rowRange(k);
      jac_.row(r).segment(nv_ + s.wrench_offset, s.wrench_size) =
          -scale * weight_ * frameJ_.col(c).segment(6 * k, s.wrench_size).transpose();
    }
  }
  g_.segment<6>(balanceRow_) = g0_ * f;
  g_.segment<3>(balanceRow_) += gUnit_;
  g_.segment<3>(balanceRow_ + 3) += com_.cross(gUnit_);
  jac_.block(balanceRow_ + 3, 0, 3, nv_) = -spatial::skew(gUnit_) * jcom_;
  if (stance_.equalityCount() > 0) g_.segment(equalityRow_, stance_.equalityCount()) = ebar_ * f;
  g_.segment(inequalityRow_, stance_.inequalityCount()) = zbar_ * f;

  // From velocity coordinates to x: v_lin = R' dp, v_ang = Jr dw (the constant rows have zeros there).
  base_.noalias() = jac_.leftCols<3>() * rotation_.transpose();
  jac_.leftCols<3>() = base_;
  base_.noalias() = jac_.middleCols<3>(3) * jr_;
  jac_.middleCols<3>(3) = base_;
  cached_ = true;
}

void PostureProblem::toVariables(Eigen::Ref<Eigen::VectorXd> grad) const {
  grad.head<3>() = rotation_ * grad.head<3>().eval();
  grad.segment<3>(3) = jr_.transpose() * grad.segment<3>(3).eval();
}

double PostureProblem::objective(const Eigen::Ref<const Eigen::VectorXd>& x) {
  evaluateKinematics(x);
  const Eigen::Matrix3d M = referenceRotation_.transpose() * rotation_;
  double cost = 0.5 * options_.joint_weight * (x.segment(6, nv_ - 6) - referenceJoints_).squaredNorm() +
                0.5 * options_.base_orientation_weight * (3.0 - M.trace()) +
                0.5 * options_.force_weight * x.tail(w_).squaredNorm();
  if (comTarget_) cost += 0.5 * options_.com_weight * (com_ - request_.com_target).squaredNorm();
  if (options_.torque_weight > 0.0)
    for (int c : torqueColumns_) cost += 0.5 * options_.torque_weight * std::pow(tau_(c) / model_.effort_limit(c), 2);
  return cost;
}

void PostureProblem::objectiveGradientInVelocity(Eigen::Ref<Eigen::VectorXd> grad) const {
  grad.setZero();
  grad.segment(6, nv_ - 6) = options_.joint_weight * (xk_.segment(6, nv_ - 6) - referenceJoints_);
  // d(3 - tr M)/d(body rotation) = 2 vee_skew(M), M = R_ref' R.
  const Eigen::Matrix3d M = referenceRotation_.transpose() * rotation_;
  grad.segment<3>(3) = options_.base_orientation_weight * veeSkew(M);
  if (comTarget_) grad.head(nv_).noalias() += options_.com_weight * (jcom_.transpose() * (com_ - request_.com_target));
  grad.tail(w_) = options_.force_weight * xk_.tail(w_);
}

void PostureProblem::addTorqueGradient(const Eigen::VectorXd& weights, Eigen::Ref<Eigen::VectorXd> grad) {
  yq_.resize(nv_);
  torques_.weightedDerivative(model_, data_, weights, yq_);
  grad.head(nv_) += yq_;
  auto yf = grad.tail(w_);
  for (int k = 0; k < static_cast<int>(request_.contacts.size()); ++k) {
    const StanceRows s = stance_.rowRange(k);
    yf.segment(s.wrench_offset, s.wrench_size).noalias() -= weight_ *
                                                            (frameJ_.middleRows(6 * k, s.wrench_size) * weights);
  }
}

void PostureProblem::gradient(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad) {
  evaluateKinematics(x);
  objectiveGradientInVelocity(grad);
  if (options_.torque_weight > 0.0) {
    torqueWeights_.setZero(nv_);
    for (int c : torqueColumns_)
      torqueWeights_(c) = options_.torque_weight * tau_(c) / std::pow(model_.effort_limit(c), 2);
    addTorqueGradient(torqueWeights_, grad);
  }
  toVariables(grad);
}

void PostureProblem::constraints(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) {
  evaluate(x);
  g = g_;
}

const Eigen::MatrixXd& PostureProblem::jacobian(const Eigen::Ref<const Eigen::VectorXd>& x) {
  evaluate(x);
  return jac_;
}

void PostureProblem::lagrangianGradient(const Eigen::Ref<const Eigen::VectorXd>& x, double sigma,
                                        const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                        Eigen::Ref<Eigen::VectorXd> out) {
  evaluateKinematics(x);
  objectiveGradientInVelocity(out);
  out *= sigma;
  auto yq = out.head(nv_);
  auto yf = out.tail(w_);
  const int targets = static_cast<int>(request_.contacts.size());
  for (int k = 0; k < targets; ++k) {
    const ContactTarget& t = request_.contacts[static_cast<std::size_t>(k)];
    const auto J = frameJ_.middleRows(6 * k, 6);
    const int r = placementRow_[k];
    if (t.contact.kind() == ContactKind::Point) {
      yq.noalias() += J.topRows<3>().transpose() * lambda.segment<3>(r);
    } else {
      const Transform& placement = placements_[static_cast<std::size_t>(k)];
      const Eigen::Vector3d offset = placement.rotation * wrenchPointInFrame(t);
      const Eigen::Vector3d phi = rotationLog(t.rotation.transpose() * placement.rotation);
      const Eigen::Vector3d lp = lambda.segment<3>(r);
      yq.noalias() += J.topRows<3>().transpose() * lp;
      const Eigen::Vector3d angular = spatial::skew(offset).transpose() * lp +
                                      orientationRate(phi, placement.rotation).transpose() * lambda.segment<3>(r + 3);
      yq.noalias() += J.bottomRows<3>().transpose() * angular;
    }
  }
  if (comBox_) yq.noalias() += jcom_.transpose() * lambda.segment<3>(comRow_);
  // The torque rows' multipliers and the torque cost's gradient share one pass (both are
  // weighted sums of the torques' gradients).
  torqueWeights_.setZero(nv_);
  for (std::size_t t = 0; t < torqueColumns_.size(); ++t) {
    const int c = torqueColumns_[t];
    const double effort = model_.effort_limit(c);
    torqueWeights_(c) = lambda(torqueRow_ + static_cast<int>(t)) / effort +
                        sigma * options_.torque_weight * tau_(c) / (effort * effort);
  }
  addTorqueGradient(torqueWeights_, out);
  yq.noalias() += jcom_.transpose() * (spatial::skew(gUnit_) * lambda.segment<3>(balanceRow_ + 3));
  yf.noalias() += g0_.transpose() * lambda.segment<6>(balanceRow_);
  if (stance_.equalityCount() > 0)
    yf.noalias() += ebar_.transpose() * lambda.segment(equalityRow_, stance_.equalityCount());
  yf.noalias() += zbar_.transpose() * lambda.segment(inequalityRow_, stance_.inequalityCount());
  toVariables(out);
}

const Eigen::MatrixXd& PostureProblem::lagrangianHessian(const Eigen::Ref<const Eigen::VectorXd>& x, double sigma,
                                                         const Eigen::Ref<const Eigen::VectorXd>& lambda) {
  hessian_.setZero(n_, n_);
  lagrangianGradient_.resize(n_);
  shifted_.resize(n_);
  xh_ = x;
  lagrangianGradient(xh_, sigma, lambda, lagrangianGradient_);
  auto step = [&](int j) { return 1e-7 * (1.0 + std::abs(x(j))); };
  const bool grouped = !comTarget_ && groupedHessian_;  // a CoM target's cost couples every pair of joints
  for (int j = 0; j < (grouped ? 6 : nv_); ++j) {
    const double h = step(j);
    xh_(j) = x(j) + h;
    lagrangianGradient(xh_, sigma, lambda, shifted_);
    hessian_.col(j) = (shifted_ - lagrangianGradient_) / h;
    xh_(j) = x(j);
  }
  if (grouped) {
    for (const auto& group : hessianGroups_) {
      for (int j : group) xh_(j) = x(j) + step(j);
      lagrangianGradient(xh_, sigma, lambda, shifted_);
      for (int j : group) {
        const double h = step(j);
        for (int r : hessianRows_[static_cast<std::size_t>(j)])
          hessian_(r, j) = (shifted_(r) - lagrangianGradient_(r)) / h;
        xh_(j) = x(j);
      }
    }
    // The base rows of the joint columns, from the base columns.
    hessian_.block(0, 6, 6, nv_ - 6) = hessian_.block(6, 0, nv_ - 6, 6).transpose();
  }
  // The configuration block symmetrised; the cross terms come from the force rows of those
  // columns; the force block is the objective's.
  hessian_.topLeftCorner(nv_, nv_) =
      0.5 * (hessian_.topLeftCorner(nv_, nv_) + hessian_.topLeftCorner(nv_, nv_).transpose()).eval();
  hessian_.topRightCorner(nv_, w_) = hessian_.bottomLeftCorner(w_, nv_).transpose();
  auto forces = hessian_.bottomRightCorner(w_, w_);
  forces.setZero();
  forces.diagonal().setConstant(sigma * options_.force_weight);
  if (options_.torque_weight > 0.0) {
    // d tau_c / d f = -W (the torque column c of the wrench points' Jacobians), at x itself (the
    // differences above left the kinematics at a shifted point).
    evaluateKinematics(x);
    const int targets = static_cast<int>(request_.contacts.size());
    for (int c : torqueColumns_) {
      forceColumn_.setZero(w_);
      for (int k = 0; k < targets; ++k) {
        const StanceRows s = stance_.rowRange(k);
        forceColumn_.segment(s.wrench_offset, s.wrench_size) = frameJ_.col(c).segment(6 * k, s.wrench_size);
      }
      // v v' with v = sqrt(scale) a_c: exactly symmetric in floating point.
      forceColumn_ *= std::sqrt(sigma * options_.torque_weight) * weight_ / model_.effort_limit(c);
      forces.noalias() += forceColumn_ * forceColumn_.transpose();
    }
  }
  return hessian_;
}

void PostureProblem::jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> values) {
  evaluate(x);
  for (std::size_t e = 0; e < structure_.size(); ++e)
    values(static_cast<Eigen::Index>(e)) = jac_(structure_[e].first, structure_[e].second);
}

}  // namespace dbm::planning::detail
