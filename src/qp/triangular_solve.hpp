#pragma once
// Triangular solves with one right-hand side on a column-major block (leading dimension ld),
// four columns at a time.
//
// At the solver's sizes (r <= a few hundred) these run in place of Eigen's triangular solves:
// Eigen's work through panels of eight and a matrix-vector product per panel, whose set-up
// costs about as much as the arithmetic here. Four columns per pass load and store x once per
// four multiply-adds, and every inner loop runs over contiguous memory. The compiler vectorises
// the column updates; the dot products are reductions, which it would not reorder, so they are
// written with Eigen's packets (SSE, AVX or NEON, whichever Eigen was built for).
//
// The forms (T the r x r block): T lower with its diagonal, x <- T^-1 x and x <- T^-T x; T unit
// upper (its diagonal taken as 1, the strictly lower part ignored), x <- T^-1 x and x <- T^-T x.
// The lower forms take the inverses of T's diagonal (inv): a division per entry, in a chain of
// dependent ones, costs more time than the rest of the solve.

#include <Eigen/Core>

namespace dbm::detail::triangular {

/// The four consecutive columns j..j+3 of T.
struct FourColumns {
  const double *c0, *c1, *c2, *c3;
};
inline FourColumns fourColumns(const double* T, long ld, int j) {
  const double* c0 = T + j * ld;
  return {c0, c0 + ld, c0 + 2 * ld, c0 + 3 * ld};
}

/// s[t] = sum over k < len of c_t[k] x[k], for the four columns c_0..c_3.
inline void dot4(const double* c0, const double* c1, const double* c2, const double* c3, const double* x, int len,
                 double s[4]) {
  using namespace Eigen::internal;
  using Packet = packet_traits<double>::type;
  constexpr int kSize = packet_traits<double>::size;
  Packet a0 = pset1<Packet>(0.0), a1 = a0, a2 = a0, a3 = a0;
  int k = 0;
  for (; k + kSize <= len; k += kSize) {
    const Packet v = ploadu<Packet>(x + k);
    a0 = pmadd(ploadu<Packet>(c0 + k), v, a0);
    a1 = pmadd(ploadu<Packet>(c1 + k), v, a1);
    a2 = pmadd(ploadu<Packet>(c2 + k), v, a2);
    a3 = pmadd(ploadu<Packet>(c3 + k), v, a3);
  }
  s[0] = predux(a0);
  s[1] = predux(a1);
  s[2] = predux(a2);
  s[3] = predux(a3);
  for (; k < len; ++k) {
    s[0] += c0[k] * x[k];
    s[1] += c1[k] * x[k];
    s[2] += c2[k] * x[k];
    s[3] += c3[k] * x[k];
  }
}

/// x <- L^-1 x, L lower triangular (forward substitution by columns); inv[i] = 1 / L(i, i).
inline void solveLower(const double* __restrict L, long ld, int r, const double* __restrict inv, double* __restrict x) {
  int j = 0;
  for (; j + 4 <= r; j += 4) {
    const auto [c0, c1, c2, c3] = fourColumns(L, ld, j);
    const double a0 = x[j] * inv[j];
    const double a1 = (x[j + 1] - c0[j + 1] * a0) * inv[j + 1];
    const double a2 = (x[j + 2] - c0[j + 2] * a0 - c1[j + 2] * a1) * inv[j + 2];
    const double a3 = (x[j + 3] - c0[j + 3] * a0 - c1[j + 3] * a1 - c2[j + 3] * a2) * inv[j + 3];
    x[j] = a0;
    x[j + 1] = a1;
    x[j + 2] = a2;
    x[j + 3] = a3;
    for (int i = j + 4; i < r; ++i) x[i] -= (c0[i] * a0 + c1[i] * a1) + (c2[i] * a2 + c3[i] * a3);
  }
  for (; j < r; ++j) {
    const double* __restrict c = L + j * ld;
    const double a = x[j] * inv[j];
    x[j] = a;
    for (int i = j + 1; i < r; ++i) x[i] -= c[i] * a;
  }
}

/// x <- U^-1 x, U unit upper triangular (back substitution by columns).
inline void solveUnitUpper(const double* __restrict U, long ld, int r, double* __restrict x) {
  int j = r;  // columns j.. are done
  for (; j >= 4; j -= 4) {
    const int b = j - 4;
    const auto [c0, c1, c2, c3] = fourColumns(U, ld, b);
    const double a3 = x[b + 3];
    const double a2 = x[b + 2] - c3[b + 2] * a3;
    const double a1 = x[b + 1] - c3[b + 1] * a3 - c2[b + 1] * a2;
    const double a0 = x[b] - c3[b] * a3 - c2[b] * a2 - c1[b] * a1;
    x[b] = a0;
    x[b + 1] = a1;
    x[b + 2] = a2;
    for (int i = 0; i < b; ++i) x[i] -= (c0[i] * a0 + c1[i] * a1) + (c2[i] * a2 + c3[i] * a3);
  }
  for (--j; j >= 0; --j) {
    const double* __restrict c = U + j * ld;
    const double a = x[j];
    for (int i = 0; i < j; ++i) x[i] -= c[i] * a;
  }
}

/// x <- U^-T x, U unit upper triangular (forward substitution by dot products of columns).
inline void solveUnitUpperTransposed(const double* __restrict U, long ld, int r, double* __restrict x) {
  int i = 0;
  for (; i + 4 <= r; i += 4) {
    const auto [c0, c1, c2, c3] = fourColumns(U, ld, i);
    double s[4];
    dot4(c0, c1, c2, c3, x, i, s);
    const double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
    const double a0 = x[i] - s0;
    const double a1 = x[i + 1] - s1 - c1[i] * a0;
    const double a2 = x[i + 2] - s2 - c2[i] * a0 - c2[i + 1] * a1;
    const double a3 = x[i + 3] - s3 - c3[i] * a0 - c3[i + 1] * a1 - c3[i + 2] * a2;
    x[i] = a0;
    x[i + 1] = a1;
    x[i + 2] = a2;
    x[i + 3] = a3;
  }
  for (; i < r; ++i) {
    const double* __restrict c = U + i * ld;
    double s = 0;
    for (int k = 0; k < i; ++k) s += c[k] * x[k];
    x[i] -= s;
  }
}

/// x <- L^-T x, L lower triangular (back substitution by dot products of columns); inv[i] =
/// 1 / L(i, i).
inline void solveLowerTransposed(const double* __restrict L, long ld, int r, const double* __restrict inv,
                                 double* __restrict x) {
  int i = r;  // entries i.. are done
  for (; i >= 4; i -= 4) {
    const int b = i - 4;
    const auto [c0, c1, c2, c3] = fourColumns(L, ld, b);
    double s[4];
    dot4(c0 + i, c1 + i, c2 + i, c3 + i, x + i, r - i, s);
    const double a3 = (x[b + 3] - s[3]) * inv[b + 3];
    const double a2 = (x[b + 2] - s[2] - c2[b + 3] * a3) * inv[b + 2];
    const double a1 = (x[b + 1] - s[1] - c1[b + 2] * a2 - c1[b + 3] * a3) * inv[b + 1];
    const double a0 = (x[b] - s[0] - c0[b + 1] * a1 - c0[b + 2] * a2 - c0[b + 3] * a3) * inv[b];
    x[b] = a0;
    x[b + 1] = a1;
    x[b + 2] = a2;
    x[b + 3] = a3;
  }
  for (--i; i >= 0; --i) {
    const double* __restrict c = L + i * ld;
    double s = 0;
    for (int k = i + 1; k < r; ++k) s += c[k] * x[k];
    x[i] = (x[i] - s) * inv[i];
  }
}

}  // namespace dbm::detail::triangular
