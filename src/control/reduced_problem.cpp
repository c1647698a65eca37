#include "reduced_problem.hpp"

#include <algorithm>
#include <cmath>

namespace dbm::control::detail {

namespace {
constexpr int kNarrow = 8;  // most columns of a block multiplied by narrowProduct

// out = M P for M with at most kNarrow columns (a DBM's rows have 6, a point contact's 3): two
// columns of out at a time, each packet of rows accumulated in registers over M's columns (the
// blocked product's packing and zeroing of out cost more than the arithmetic at these shapes).
template <class Out, class Right>
void narrowProduct(const Eigen::MatrixXd& M, const Right& P, Out& out) {
  using namespace Eigen::internal;
  using Packet = packet_traits<double>::type;
  constexpr int kSize = packet_traits<double>::size;
  const int rows = static_cast<int>(M.rows()), depth = static_cast<int>(M.cols()), cols = static_cast<int>(P.cols());
  const int full = rows - rows % kSize;
  Packet b0[kNarrow], b1[kNarrow];
  int j = 0;
  for (; j + 2 <= cols; j += 2) {
    for (int k = 0; k < depth; ++k) {
      b0[k] = pset1<Packet>(P(k, j));
      b1[k] = pset1<Packet>(P(k, j + 1));
    }
    double* __restrict o0 = out.col(j).data();
    double* __restrict o1 = out.col(j + 1).data();
    for (int i = 0; i < full; i += kSize) {
      const Packet m = ploadu<Packet>(M.col(0).data() + i);
      Packet a0 = pmul(m, b0[0]), a1 = pmul(m, b1[0]);
      for (int k = 1; k < depth; ++k) {
        const Packet mk = ploadu<Packet>(M.col(k).data() + i);
        a0 = padd(a0, pmul(mk, b0[k]));
        a1 = padd(a1, pmul(mk, b1[k]));
      }
      pstoreu(o0 + i, a0);
      pstoreu(o1 + i, a1);
    }
    for (int i = full; i < rows; ++i) {
      double s0 = M(i, 0) * P(0, j), s1 = M(i, 0) * P(0, j + 1);
      for (int k = 1; k < depth; ++k) {
        s0 += M(i, k) * P(k, j);
        s1 += M(i, k) * P(k, j + 1);
      }
      o0[i] = s0;
      o1[i] = s1;
    }
  }
  for (; j < cols; ++j) {
    double* __restrict o = out.col(j).data();
    for (int i = 0; i < rows; ++i) {
      double s = M(i, 0) * P(0, j);
      for (int k = 1; k < depth; ++k) s += M(i, k) * P(k, j);
      o[i] = s;
    }
  }
}
}  // namespace

void ReducedProblem::allocate(const TaskRows& rows, int d) {
  d_ = d;
  levels_.clear();
  int offset = 0;
  for (const LevelRows& level : rows.levels()) {
    ReducedLevel out;
    out.equality = level.inequality_rows == 0;
    out.rows = level.equality_rows + level.inequality_rows;
    if (out.equality) {
      out.G.setZero(out.rows, d);
      out.r.setZero(out.rows);
    } else {
      out.offset = offset;
      offset += out.rows;
    }
    levels_.push_back(std::move(out));
  }
  C_.setZero(offset, d);
  norms_.setZero(offset);
  factorOf_.assign(static_cast<std::size_t>(offset), 0);
  formed_.assign(static_cast<std::size_t>(offset), 1);  // no factors yet: C stays 0
  int widest = 1;
  for (const LevelRows& level : rows.levels())
    for (const RowBlock& b : level.blocks) widest = std::max(widest, b.cols);
  gram_.setZero(widest, widest);
  lower_.setZero(offset);
  upper_.setZero(offset);
  offset_.setZero(offset);
  Hr_.setIdentity(d, d);
  gr_.setZero(d);
  std::size_t blocks = 0;
  for (const LevelRows& level : rows.levels()) blocks += level.blocks.size();
  factors_.clear();
  factors_.reserve(blocks);
  step_.setZero(rows.sizes().nx());
  phi_.setZero(rows.sizes().nx(), d);
  // Sizes the factor once. Not LLT(d): that constructor leaves info() uninitialised, and moving
  // it here loads the garbage enum (UBSan).
  llt_.compute(Eigen::MatrixXd::Identity(d, d));
}

void ReducedProblem::fill(const TaskRows& rows, const LevelZero& zero, double forceWeight) {
  const Sizes& sizes = rows.sizes();
  const Eigen::VectorXd& x0 = zero.x0();
  // u is scaled so that |tau|^2 + |F|^2 = |u|^2 (+ linear terms): with W = L L' that metric's
  // Hessian on level 0's basis (positive definite: a direction keeping tau and F has H qdd = 0),
  // the basis used is Phi L^-T.
  {
    const auto phiTau = zero.phi().middleRows(sizes.nv, sizes.na);
    const auto phiF = zero.phi().bottomRows(sizes.nf);
    // Its lower triangle only (all the factorisation reads): two symmetric rank updates.
    Hr_.triangularView<Eigen::Lower>().setZero();
    Hr_.selfadjointView<Eigen::Lower>().rankUpdate(phiTau.transpose());
    Hr_.selfadjointView<Eigen::Lower>().rankUpdate(phiF.transpose());
    llt_.compute(Hr_);
    phi_ = zero.phi();
    llt_.matrixU().solveInPlace<Eigen::OnTheRight>(phi_);
  }
  // The tie-break R = |x0_tau + Phi_tau u|^2 + w |x0_F + Phi_F u|^2 = u' Hr u + 2 gr' u + const,
  // Hr = I - (1 - w) Phi_F' Phi_F on the scaled basis (eigenvalues in [w, 1]).
  const auto phiF = phi_.bottomRows(sizes.nf);
  Hr_.triangularView<Eigen::Lower>().setZero();
  Hr_.selfadjointView<Eigen::Lower>().rankUpdate(phiF.transpose(), -(1.0 - forceWeight));
  Hr_.triangularView<Eigen::StrictlyUpper>() = Hr_.transpose();  // the QP solver reads both triangles
  Hr_.diagonal().array() += 1.0;
  // Its eigenvalues lie in [min(1, w), max(1, w)] up to the rounding of the scaled basis
  // (Phi_tau' Phi_tau + Phi_F' Phi_F = I to a few ulps times the condition of L), far below
  // half of min(1, w) unless w is tiny; then no bound is claimed.
  tieBreakMin_ = forceWeight >= 1e-6 ? 0.5 * std::min(1.0, forceWeight) : 0.0;
  gr_.noalias() = phi_.middleRows(sizes.nv, sizes.na).transpose() * x0.segment(sizes.nv, sizes.na);
  gr_.noalias() += forceWeight * (phiF.transpose() * x0.tail(sizes.nf));
  const Eigen::MatrixXd& phi = phi_;
  factors_.clear();
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    ReducedLevel& out = levels_[k];
    int row = out.equality ? 0 : out.offset;
    out.scale = 0.0;
    for (const RowBlock& b : rows.levels()[k].blocks) {
      const int start = sizes.start(b.segment) + b.column;
      const auto phiBlock = phi.middleRows(start, b.cols);
      const auto x0Block = x0.segment(start, b.cols);
      auto value = out.equality ? out.r.segment(row, b.rows) : offset_.segment(row, b.rows);
      if (out.equality) {
        out.scale += (b.identity ? 1.0 : b.matrix.squaredNorm()) * phiBlock.squaredNorm();
        auto target = out.G.middleRows(row, b.rows);
        if (b.identity)
          target = phiBlock;
        else if (b.matrix.cols() >= 1 && b.matrix.cols() <= kNarrow)
          narrowProduct(b.matrix, phiBlock, target);
        else
          target.noalias() = b.matrix * phiBlock;
      } else {
        // C's rows are formed when read (row()); their norms now, |m_i phi_b|^2 = m_i (phi_b phi_b') m_i'.
        std::fill(factorOf_.begin() + row, factorOf_.begin() + row + b.rows, static_cast<int>(factors_.size()));
        std::fill(formed_.begin() + row, formed_.begin() + row + b.rows, 0);
        factors_.push_back({row, b.rows, start, b.cols, b.identity ? nullptr : &b.matrix});
        if (b.identity) {
          norms_.segment(row, b.rows) = phiBlock.rowwise().norm();
        } else {
          auto gram = gram_.topLeftCorner(b.cols, b.cols);
          gram.noalias() = phiBlock * phiBlock.transpose();
          auto square = norms_.segment(row, b.rows);  // column pairs, each a pass over the rows
          square.setZero();
          for (int a = 0; a < b.cols; ++a)
            for (int c = 0; c <= a; ++c)
              square += ((a == c ? 1.0 : 2.0) * gram(a, c)) * b.matrix.col(a).cwiseProduct(b.matrix.col(c));
          square = square.cwiseMax(0.0).cwiseSqrt();
        }
      }
      if (b.identity)
        value = x0Block;
      else
        value.noalias() = b.matrix * x0Block;
      // Rows on x read M x = M x0 + (M Phi) u: move M x0 to the other side.
      if (out.equality) {
        value = b.b - value;
      } else if (b.equality) {
        lower_.segment(row, b.rows) = b.b - value;
        upper_.segment(row, b.rows) = b.b - value;
      } else {
        lower_.segment(row, b.rows) = b.lower - value;
        upper_.segment(row, b.rows) = b.upper - value;
      }
      row += b.rows;
    }
    out.scale = std::sqrt(out.scale);
  }
}

void ReducedProblem::formRow(int i) const {
  const Factor& f = factors_[static_cast<std::size_t>(factorOf_[static_cast<std::size_t>(i)])];
  const int local = i - f.row;
  if (f.matrix == nullptr) {
    C_.row(i) = phi_.row(f.start + local);
  } else {
    const Eigen::MatrixXd& M = *f.matrix;
    for (int c = 0; c < d_; ++c) {
      double sum = 0.0;
      for (int k = 0; k < f.cols; ++k) sum += M(local, k) * phi_(f.start + k, c);
      C_(i, c) = sum;
    }
  }
  formed_[static_cast<std::size_t>(i)] = 1;
}

void ReducedProblem::formAll() const {
  // Block by block, as one narrow product each (the slack problems and the last round of a QP
  // read every row).
  for (const Factor& f : factors_) {
    const auto first = formed_.begin() + f.row, last = first + f.rows;
    if (std::find(first, last, 0) == last) continue;
    auto target = C_.middleRows(f.row, f.rows);
    const auto phiBlock = phi_.middleRows(f.start, f.cols);
    if (f.matrix == nullptr)
      target = phiBlock;
    else if (f.cols >= 1 && f.cols <= kNarrow)
      narrowProduct(*f.matrix, phiBlock, target);
    else
      target.noalias() = *f.matrix * phiBlock;
    std::fill(first, last, 1);
  }
}

void ReducedProblem::multiplyC(const Eigen::VectorXd& u, Eigen::VectorXd& out) const {
  step_.noalias() = phi_ * u;
  for (const Factor& f : factors_) {
    if (f.matrix == nullptr)
      out.segment(f.row, f.rows) = step_.segment(f.start, f.rows);
    else {  // column by column (a product would zero its destination first)
      auto target = out.segment(f.row, f.rows);
      const Eigen::MatrixXd& M = *f.matrix;
      if (f.cols == 0) {
        target.setZero();
        continue;
      }
      target = step_[f.start] * M.col(0);
      for (int k = 1; k < f.cols; ++k) target += step_[f.start + k] * M.col(k);
    }
  }
}

}  // namespace dbm::control::detail
