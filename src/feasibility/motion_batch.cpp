// checkMotionBatch: the margin LP of MotionChecker::check over rows of demands, on worker threads.
#include <dbm/feasibility/motion_batch.hpp>

#include "../common/parallel.hpp"
#include "../common/validate.hpp"
#include "motion_programs.hpp"

#include <cmath>
#include <string>

namespace dbm {

namespace {

// Shape and finiteness of one N x 3 demand array; `count` is N (fixed by coms).
void requireDemandRows(const Eigen::MatrixXd& rows, Eigen::Index count, const char* name) {
  if (rows.cols() != 3 || rows.rows() != count)
    detail::fail(std::string(name) + " must be " + detail::show(count) + " x 3 (one row per demand), got " +
                 detail::show(rows.rows()) + " x " + detail::show(rows.cols()));
  detail::requireFinite(rows, name);
}

}  // namespace

MotionCheckBatch checkMotionBatch(const Stance& stance, double mass, const Eigen::MatrixXd& coms,
                                  const Eigen::MatrixXd& com_accelerations,
                                  const Eigen::MatrixXd& angular_momentum_rates, const Eigen::Vector3d& gravity,
                                  int threads, double tolerance, bool warm_start) {
  // Every input is checked before any work starts (a demand's own checks repeat them per row).
  if (!(mass > 0) || !std::isfinite(mass)) detail::fail("mass must be finite and > 0, got " + detail::show(mass));
  if (coms.cols() != 3)
    detail::fail("coms must be N x 3 (one row per demand), got " + detail::show(coms.rows()) + " x " +
                 detail::show(coms.cols()));
  const Eigen::Index n = coms.rows();
  requireDemandRows(coms, n, "coms");
  requireDemandRows(com_accelerations, n, "com_accelerations");
  requireDemandRows(angular_momentum_rates, n, "angular_momentum_rates");
  detail::requireFinite(gravity, "gravity");
  const int workers = detail::workerCount(threads, static_cast<std::size_t>(n));

  MotionCheckBatch out;
  out.feasible.setConstant(n, false);
  out.margin.setConstant(n, -kInf);
  out.wrenches.setZero(n, stance.wrenchSize());
  out.status.assign(static_cast<std::size_t>(n), QPStatus::NotRun);
  detail::parallelChunks(static_cast<std::size_t>(n), workers, [&](std::size_t begin, std::size_t end) {
    detail::MotionPrograms programs(stance, tolerance);  // checks the stance and the tolerance
    MotionDemand demand;
    demand.mass = mass;
    demand.gravity = gravity;
    for (std::size_t k = begin; k < end; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      demand.com = coms.row(i).transpose();
      demand.com_acceleration = com_accelerations.row(i).transpose();
      demand.angular_momentum_rate = angular_momentum_rates.row(i).transpose();
      if (!warm_start) programs.resetWarmStart();  // cold, as a fresh checker's first call
      const MotionCheck& check = programs.check(demand, -1);
      out.feasible(i) = check.feasible;
      out.margin(i) = check.margin;
      out.wrenches.row(i) = check.wrenches.transpose();
      out.status[k] = check.status;
    }
  });
  return out;
}

}  // namespace dbm
