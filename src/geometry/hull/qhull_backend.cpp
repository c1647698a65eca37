// Qhull (libqhull_r, the reentrant C library) as a hull backend.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "hull.hpp"

namespace dbm::detail {

namespace {

// Captures what Qhull writes to its error stream so a failure can be reported in the exception.
class ErrorStream {
 public:
  ErrorStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~ErrorStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  FILE* file() const { return file_; }
  std::string text() {
    if (file_) std::fflush(file_);
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_;
};

}  // namespace

Hyperplanes qhullHyperplanes(const Eigen::MatrixXd& points, bool merge) {
  const int dim = static_cast<int>(points.rows());
  const int count = static_cast<int>(points.cols());
  // Qhull wants contiguous point-major coordinates: a column-major d x N matrix already is.
  std::vector<coordT> coords(points.data(), points.data() + points.size());
  // Merging (Qhull's default) makes one facet per hyperplane of a symmetric foot but costs
  // most of the run time; Q0 skips it and leaves the merge to the caller. "Pp" silences
  // precision warnings on the error stream.
  char mergedOptions[] = "qhull Pp";
  char fastOptions[] = "qhull Pp Q0";
  char* options = merge ? mergedOptions : fastOptions;
  ErrorStream err;
  qhT qhStorage;
  qhT* qh = &qhStorage;
  qh_zero(qh, err.file());
  // qh_new_qhull without its closing output checks and output preparation (about a tenth of
  // the run): the caller validates every hyperplane against the points itself.
  qh_meminit(qh, err.file());
  qh_initqhull_start(qh, nullptr, nullptr, err.file());
  int exitCode = setjmp(qh->errexit);
  if (exitCode == 0) {
    qh->NOerrexit = False;
    qh_initflags(qh, options);
    qh_init_B(qh, coords.data(), count, dim, False);
    qh_qhull(qh);
  }
  qh->NOerrexit = True;
  Hyperplanes out;
  if (exitCode == 0) {
    int facets = 0;
    facetT* facet;
    FORALLfacets { ++facets; }
    out.normals.resize(dim, facets);
    out.offsets.resize(facets);
    int f = 0;
    FORALLfacets {
      // Qhull: outward normal n with n.x + offset <= 0 inside; flip to the inward convention.
      for (int k = 0; k < dim; ++k) out.normals(k, f) = -facet->normal[k];
      out.offsets(f) = facet->offset;
      ++f;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (exitCode != 0)
    throw std::runtime_error("Qhull failed (exit code " + std::to_string(exitCode) + "): " + err.text());
  return out;
}

}  // namespace dbm::detail
