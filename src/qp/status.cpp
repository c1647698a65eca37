#include <dbm/qp/result.hpp>

namespace dbm {

const char* toString(QPStatus status) {
  switch (status) {
    case QPStatus::NotRun: return "not_run";
    case QPStatus::Optimal: return "optimal";
    case QPStatus::Infeasible: return "infeasible";
    case QPStatus::LeastViolation: return "least_violation";
    case QPStatus::Unbounded: return "unbounded";
    case QPStatus::MaxIterations: return "max_iterations";
    case QPStatus::TimeLimit: return "time_limit";
  }
  return "unknown";
}

}  // namespace dbm
