// Composite inertias in world coordinates. Because they are kept about the world origin, the
// inertia of a subtree is a plain sum, and Ic * S_c (a force per velocity column) gives at once
// a column of H (projected on the ancestors' subspaces), of the CoM Jacobian (its linear part
// over the mass) and of the centroidal momentum matrix (moved to the CoM).
#include "mass_properties.hpp"


namespace dbm::detail {

void placeBodyInertias(const Model& model, Data& data) {
  data.oinertia[0].setZero();  // the world's body does not move
  for (int i = 1; i < model.njoints; ++i) {
    const BodyInertia& body = model.inertias[i];
    const Transform& placement = data.oMi[i];
    WorldInertia& out = data.oinertia[i];
    const Eigen::Vector3d c = placement.act(body.com);
    out.mass = body.mass;
    out.first_moment = body.mass * c;
    out.inertia_at_origin = placement.rotation * body.inertia * placement.rotation.transpose() -
                            body.mass * spatial::skewSquared(c);
  }
}

void accumulateComposites(const Model& model, Data& data) {
  for (int i = 0; i < model.njoints; ++i) data.ocomposite[i] = data.oinertia[i];
  for (int i = model.njoints - 1; i > 0; --i) data.ocomposite[model.parents[i]] += data.ocomposite[i];
}

void fillCompositeProducts(const Model& model, Data& data, CompositeOutputs outputs) {
  const WorldInertia& all = data.ocomposite[0];
  data.com = all.mass > 0.0 ? Eigen::Vector3d(all.first_moment / all.mass) : Eigen::Vector3d::Zero();
  const double inverse_mass = all.mass > 0.0 ? 1.0 / all.mass : 0.0;
  if (outputs.inertia_matrix) data.H.setZero();
  for (int i = model.njoints - 1; i > 0; --i) {
    for (int c = model.idx_v[i]; c < model.idx_v[i] + model.nv_joint[i]; ++c) {
      // Momentum of the subtree of i moving with column c alone.
      const Vector6d force = data.ocomposite[i].momentum(data.J.col(c));
      if (outputs.com_jacobian) data.Jcom.col(c) = inverse_mass * force.head<3>();
      if (outputs.centroidal_matrix) {
        data.Ag.col(c).head<3>() = force.head<3>();
        data.Ag.col(c).tail<3>() = force.tail<3>() - data.com.cross(force.head<3>());
      }
      if (!outputs.inertia_matrix) continue;
      // Only the ancestors (and i itself) couple with column c.
      for (int j = i; j > 0; j = model.parents[j]) {
        for (int l = model.idx_v[j]; l < model.idx_v[j] + model.nv_joint[j]; ++l) {
          const double entry = data.J.col(l).dot(force);
          data.H(l, c) = entry;
          data.H(c, l) = entry;
        }
      }
    }
  }
}

void backwardForces(const Model& model, Data& data, const std::vector<Vector6d>& accelerations, Eigen::VectorXd& tau) {
  Vector6d gravity_offset = Vector6d::Zero();  // gravity as an upward acceleration of the world
  gravity_offset.head<3>() = -model.gravity;
  for (int i = 1; i < model.njoints; ++i) {
    const WorldInertia& body = data.oinertia[i];
    data.of[i] = body.momentum(accelerations[i] + gravity_offset) +
                 spatial::crossForce(data.ov[i], body.momentum(data.ov[i]));
  }
  for (int i = model.njoints - 1; i > 0; --i) {
    const int iv = model.idx_v[i], n = model.nv_joint[i];
    tau.segment(iv, n).noalias() = data.J.middleCols(iv, n).transpose() * data.of[i];
    if (model.parents[i] > 0) data.of[model.parents[i]] += data.of[i];
  }
}

}  // namespace dbm::detail
