#pragma once
// Input checks of the dynamics entry points (internal). They throw std::invalid_argument with
// the offending name and value and never allocate unless they throw.
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

#include "../common/validate.hpp"

namespace dbm::detail {

inline void checkData(const Model& model, const Data& data) {
  if (!model.finalized) fail("model has joints or inertias added after finalize(); call model.finalize() first");
  if (data.model_nq != model.nq || data.model_nv != model.nv || data.model_njoints != model.njoints)
    fail("data was created for another model (nq " + show(data.model_nq) + ", nv " + show(data.model_nv) +
         "), this model has nq " + show(model.nq) + ", nv " + show(model.nv));
}

inline void checkVelocity(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& v, const char* name) {
  if (v.size() != model.nv)
    fail(std::string(name) + " must have size nv = " + show(model.nv) + ", got " + show(v.size()));
  requireFinite(v, name);
}

inline void checkFrame(const Model& model, int frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
    fail("frame index " + show(frame) + " is out of range [0, " + show(model.frames.size()) + ")");
  const int joint = model.frames[frame].joint;
  if (joint < 0 || joint >= model.njoints)
    fail("frame '" + model.frames[frame].name + "' is attached to joint " + show(joint) + ", which does not exist");
}

inline void requireLevel(const Data& data, KinematicsLevel needed, const char* what) {
  if (static_cast<int>(data.level) < static_cast<int>(needed))
    fail(std::string(what) + " needs forwardKinematics(model, data, q" +
         (needed == KinematicsLevel::Velocities ? ", v" : "") + ") (or computeAllTerms) to run first");
}

}  // namespace dbm::detail
