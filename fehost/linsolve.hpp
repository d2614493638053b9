// fehost/linsolve.hpp — sparse direct solve of K du = R on a fixed pattern.
// CHOLMOD (supernodal, symbolic analysis once per pattern) while the tangent
// is symmetric positive definite; UMFPACK (symbolic analysis once per
// pattern) when it is not symmetric or CHOLMOD finds it not positive definite.
// SuiteSparse's blocks of 1 MiB and more are kept for reuse (linsolve.cpp).
#pragma once
#include <string>
#include <vector>

namespace fehost {

class LinearSolver {
 public:
  LinearSolver();
  ~LinearSolver();
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;

  // CSC pattern, rows sorted in each column: both triangles, or with
  // upper_only the rows <= column (a symmetric matrix: factor() with
  // symmetric = true only).  The arrays must stay alive and keep their
  // addresses until the next set_pattern.
  void set_pattern(int n, const int* Ap, const int* Ai, bool upper_only = false);

  // Factorise the values Ax (on the pattern).  symmetric: every element
  // matrix was symmetric.  false with why() on a singular matrix.
  bool factor(const double* Ax, bool symmetric);
  // x = K^-1 b after a successful factor.
  bool solve(const double* b, double* x);

  // CHOLMOD's OpenMP regions serial (true) or with CHOLMOD's own team.
  // Default: serial when the machine has fewer processors than that team.
  void set_serial_cholmod(bool on) { serial_ = on; }
  static bool default_serial_cholmod();
  // OpenMP regions of serial CHOLMOD calls run as plain calls so far (all
  // threads): > 0 shows that fehost's GOMP_parallel interposes libgomp's.
  static long plain_regions();

  const std::string& why() const { return why_; }
  // "cholmod", "umfpack" or "cholmod+umfpack": what factor() used so far.
  std::string used() const;
  // CHOLMOD's symbolic analysis: non-zeros of L and flops of one factorisation
  double factor_nnz() const { return lnz_; }
  double factor_flops() const { return flops_; }

 private:
  void mirror_pattern();
  struct Impl;
  Impl* m_;
  std::string why_;
  double lnz_ = 0, flops_ = 0;
  bool serial_ = default_serial_cholmod();
};

}  // namespace fehost
