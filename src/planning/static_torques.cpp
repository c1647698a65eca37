#include "static_torques.hpp"

#include <dbm/spatial/transform.hpp>

namespace dbm::planning::detail {

StaticTorques::StaticTorques(const Model& model)
    : supports_(Eigen::Matrix<char, Eigen::Dynamic, Eigen::Dynamic>::Zero(model.njoints, model.njoints)),
      jointOfColumn_(static_cast<std::size_t>(model.nv)),
      force_(static_cast<std::size_t>(model.njoints)),
      moment_(static_cast<std::size_t>(model.njoints)),
      pureMoment_(static_cast<std::size_t>(model.njoints)),
      firstMoment_(static_cast<std::size_t>(model.njoints)),
      k_(static_cast<std::size_t>(model.njoints)),
      mass_(static_cast<std::size_t>(model.njoints)),
      below_(static_cast<std::size_t>(model.njoints)),
      above_(static_cast<std::size_t>(model.njoints)) {
  for (int i = 1; i < model.njoints; ++i) {
    for (int j = i; j > 0; j = model.parents[j]) supports_(j, i) = 1;
    for (int c = model.idx_v[i]; c < model.idx_v[i] + model.nv_joint[i]; ++c) jointOfColumn_[c] = i;
  }
}

void StaticTorques::compute(const Model& model, const Data& data, const std::vector<WrenchLoad>& loads,
                            Eigen::VectorXd& tau, Eigen::MatrixXd& jcom) {
  const Eigen::Vector3d& g = model.gravity;
  const Eigen::Matrix3d gx = spatial::skew(g);
  // Each body's own loads: its weight at its CoM.
  for (int i = 1; i < model.njoints; ++i) {
    const WorldInertia& body = data.oinertia[i];
    mass_[i] = body.mass;
    firstMoment_[i] = body.first_moment;
    force_[i] = body.mass * g;
    moment_[i] = body.first_moment.cross(g);
    pureMoment_[i].setZero();
    k_[i].noalias() = spatial::skew(body.first_moment) * gx;
  }
  for (const WrenchLoad& load : loads) {
    const int i = load.joint;
    force_[i] += load.force;
    moment_[i] += load.point.cross(load.force) + load.moment;
    pureMoment_[i] += load.moment;
    k_[i].noalias() += spatial::skew(load.point) * spatial::skew(load.force);
  }
  // Subtree sums (parents[i] < i).
  for (int i = model.njoints - 1; i > 0; --i) {
    const int p = model.parents[i];
    if (p == 0) continue;
    mass_[p] += mass_[i];
    firstMoment_[p] += firstMoment_[i];
    force_[p] += force_[i];
    moment_[p] += moment_[i];
    pureMoment_[p] += pureMoment_[i];
    k_[p] += k_[i];
  }

  const int nv = model.nv;
  if (tau.size() != nv) tau.resize(nv);
  for (int c = 0; c < nv; ++c) {
    const int i = jointOfColumn_[c];
    tau(c) = -(data.J.col(c).head<3>().dot(force_[i]) + data.J.col(c).tail<3>().dot(moment_[i]));
  }
  if (jcom.rows() != 3 || jcom.cols() != nv) jcom.resize(3, nv);
  const double inverse_mass = model.total_mass > 0.0 ? 1.0 / model.total_mass : 0.0;
  for (int d = 0; d < nv; ++d) {
    const int j = jointOfColumn_[d];
    jcom.col(d) = inverse_mass * (mass_[j] * data.J.col(d).head<3>() + data.J.col(d).tail<3>().cross(firstMoment_[j]));
  }
}

void StaticTorques::derivative(const Model& model, const Data& data, Eigen::MatrixXd& dtau) const {
  const int nv = model.nv;
  if (dtau.rows() != nv || dtau.cols() != nv) dtau.resize(nv, nv);
  for (int d = 0; d < nv; ++d) {
    const int j = jointOfColumn_[d];
    const Eigen::Vector3d vd = data.J.col(d).head<3>(), wd = data.J.col(d).tail<3>();
    for (int c = 0; c < nv; ++c) {
      const int i = jointOfColumn_[c];
      const Eigen::Vector3d vc = data.J.col(c).head<3>(), wc = data.J.col(c).tail<3>();
      double value = 0.0;
      if (supports(j, i)) {
        value = -(vc.dot(force_[i].cross(wd)) + wc.dot(k_[i] * wd + pureMoment_[i].cross(wd)));
      } else if (supports(i, j)) {
        value = -wc.dot(vd.cross(force_[j]) + k_[j].transpose() * wd);
      }
      dtau(c, d) = value;
    }
  }
}

void StaticTorques::weightedDerivative(const Model& model, const Data& data,
                                       const Eigen::Ref<const Eigen::VectorXd>& lambda, Eigen::Ref<Eigen::VectorXd> y) {
  for (int i = 1; i < model.njoints; ++i) {
    below_[i].setZero();
    above_[i].setZero();
  }
  for (int c = 0; c < model.nv; ++c) {
    if (lambda(c) == 0.0) continue;
    const int i = jointOfColumn_[c];
    const Eigen::Vector3d vc = data.J.col(c).head<3>(), wc = data.J.col(c).tail<3>();
    below_[i] += lambda(c) * (vc.cross(force_[i]) + k_[i].transpose() * wc + wc.cross(pureMoment_[i]));
  }
  for (int i = model.njoints - 1; i > 0; --i)
    if (model.parents[i] > 0) below_[model.parents[i]] += below_[i];
  for (int i = 1; i < model.njoints; ++i) {
    const int p = model.parents[i];
    if (p == 0) continue;
    above_[i] = above_[p];
    for (int c = model.idx_v[p]; c < model.idx_v[p] + model.nv_joint[p]; ++c)
      above_[i] += lambda(c) * data.J.col(c).tail<3>();
  }
  for (int d = 0; d < model.nv; ++d) {
    const int j = jointOfColumn_[d];
    const Eigen::Vector3d vd = data.J.col(d).head<3>(), wd = data.J.col(d).tail<3>();
    y(d) = -wd.dot(below_[j]) - vd.dot(force_[j].cross(above_[j])) - wd.dot(k_[j] * above_[j]);
  }
}

}  // namespace dbm::planning::detail
