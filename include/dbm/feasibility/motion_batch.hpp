#pragma once
// Many feasibility checks on one stance at once, for planners (paper section 3, eq. 19): the
// demands are rows of arrays and the work is shared out to worker threads.
#include <dbm/feasibility/motion_demand.hpp>
#include <dbm/geometry/stance.hpp>

#include <Eigen/Core>
#include <vector>

namespace dbm {

/// The outcomes of checkMotionBatch, one entry (or row) per demand.
struct MotionCheckBatch {
  Eigen::Array<bool, Eigen::Dynamic, 1> feasible;  ///< MotionCheck::feasible of each demand
  Eigen::VectorXd margin;                          ///< MotionCheck::margin (-inf when the equalities fail)
  Eigen::MatrixXd wrenches;                        ///< N x wrenchSize: row i is MotionCheck::wrenches of demand i
  std::vector<QPStatus> status;                    ///< of each demand's LP
};

/// The margin LP of MotionChecker::check for N demands on one stance: row i of coms,
/// com_accelerations and angular_momentum_rates (each N x 3) with the shared mass and gravity.
/// By default entry i equals MotionChecker(stance, tolerance).check(demand i) on a fresh checker,
/// bit for bit: every demand starts cold, so the results depend neither on the order nor on the
/// thread count. warm_start: each worker starts every LP from the previous demand's active set in
/// its chunk (faster when consecutive demands are alike, as along a trajectory); the margins and
/// verdicts are the same up to the LP's rounding, the wrenches may be another optimal F_ext.
/// threads: worker threads (0: all cores; never more than N). Throws std::invalid_argument naming
/// the argument (and the row) for a shape other than N x 3, a NaN or infinite entry, mass <= 0, a
/// stance without contacts, a bad tolerance or threads < 0; nothing runs then.
/// Thread safety: reads the stance only; each worker has its own programs.
MotionCheckBatch checkMotionBatch(const Stance& stance, double mass, const Eigen::MatrixXd& coms,
                                  const Eigen::MatrixXd& com_accelerations,
                                  const Eigen::MatrixXd& angular_momentum_rates,
                                  const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81), int threads = 0,
                                  double tolerance = 1e-9, bool warm_start = false);

}  // namespace dbm
