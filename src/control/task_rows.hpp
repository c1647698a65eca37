#pragma once
// The rows of the task levels on x = [qdd; tau; F_ext] (internal): their shapes from the task
// list and contacts, their values at every tick, the checks of the tasks, and the levels as
// plain matrices for hierarchy().
#include <dbm/control/output.hpp>
#include <dbm/control/tasks.hpp>
#include <dbm/dynamics/model.hpp>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "contact_set.hpp"
#include "robot_terms.hpp"

namespace dbm::control::detail {

/// The part of x a block of rows acts on.
enum class Segment { Acceleration, Torque, Wrench };

/// Sizes of x = [qdd (nv); tau (na); F_ext (nf)].
struct Sizes {
  int nv = 0, na = 0, nf = 0;
  int nx() const { return nv + na + nf; }
  int start(Segment s) const { return s == Segment::Acceleration ? 0 : s == Segment::Torque ? nv : nv + na; }
};

/// Rows M z = b (equality) or lower <= M z <= upper (inequality) on the columns
/// [column, column + cols) of one segment z of x.
struct RowBlock {
  Segment segment = Segment::Acceleration;
  int column = 0;
  int cols = 0;
  int rows = 0;
  bool equality = true;
  bool identity = false;  ///< M = I (rows == cols); `matrix` is not used
  Eigen::MatrixXd matrix;
  Eigen::VectorXd b;
  Eigen::VectorXd lower, upper;
};

struct LevelRows {
  std::string name;
  std::vector<RowBlock> blocks;
  int equality_rows = 0;
  int inequality_rows = 0;
};

/// What the rows of one tick are computed from.
struct TickState {
  const Model& model;
  const RobotTerms& terms;
  const ContactSet& contacts;
  const Eigen::Ref<const Eigen::VectorXd>& q;
  const Eigen::Ref<const Eigen::VectorXd>& v;
};

class TaskRows {
 public:
  /// Checks the tasks (as checkTasks, and names unique) and fills in their defaults (empty
  /// vectors, level names); throws std::invalid_argument naming the bad value.
  static void normalize(std::vector<Level>& levels, const Model& model);
  /// Checks frames (known), gains (finite, >= 0), targets and limits (sizes, finite values,
  /// rotations, positive limits and horizons). No heap allocation unless it throws.
  static void checkTasks(const std::vector<Level>& levels, const Model& model);

  /// Shapes the blocks for this task list and contact set.
  void allocate(const std::vector<Level>& levels, const Model& model, const ContactSet& contacts);
  /// The tasks may have been changed in place since allocate(): throws unless their row counts
  /// still match it (a FrameTask's mask decides its rows).
  void checkShapes(const std::vector<Level>& levels) const;
  /// The rows at the state of the last RobotTerms::compute and ContactSet::update. No heap
  /// allocation.
  void fill(const std::vector<Level>& levels, const TickState& state);

  const Sizes& sizes() const { return sizes_; }
  const std::vector<LevelRows>& levels() const { return levels_; }
  int inequalityRows() const { return inequalityRows_; }

  /// The level's residual |A x - b|^2 + |max(0, C x - upper)|^2 + |max(0, lower - C x)|^2.
  double residual(int level, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// The level as dense matrices on x.
  HierarchyLevel dense(int level) const;

 private:
  Sizes sizes_;
  std::vector<LevelRows> levels_;
  int inequalityRows_ = 0;
  std::vector<std::string> wrenchContacts_;  // each ContactWrenchTask's contact at allocate(), in order
  Eigen::MatrixXd J6_;                       // 6 x nv scratch
  Eigen::VectorXd error_;                    // nv scratch
  mutable Eigen::VectorXd values_;           // residual()'s scratch: one block's rows at x
};

}  // namespace dbm::control::detail
