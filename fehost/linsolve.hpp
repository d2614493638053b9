// fehost/linsolve.hpp — sparse direct solve of K du = R on a fixed pattern.
// CHOLMOD (supernodal, symbolic analysis once per pattern) while the tangent
// is symmetric positive definite; UMFPACK (symbolic analysis once per
// pattern) when it is not symmetric or CHOLMOD finds it not positive definite.
// With two threads a large SPD tangent is split by one level of nested
// dissection and CHOLMOD factorises the two subdomains at once, the separator's
// Schur complement densely (linsolve_split.hpp; fehost/README.md).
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
  // matrix was symmetric.  false with why() on a singular matrix, and with
  // lu_if_not_spd = false on a symmetric one that is not positive definite
  // (not_spd() then; the pattern stays on CHOLMOD) instead of going to UMFPACK.
  bool factor(const double* Ax, bool symmetric, bool lu_if_not_spd = true);
  bool not_spd() const { return not_spd_; }
  // x = K^-1 b after a successful factor.
  bool solve(const double* b, double* x);

  // CHOLMOD's OpenMP regions serial (true) or with CHOLMOD's own team.
  // Default: serial when the machine has fewer processors than that team.
  void set_serial_cholmod(bool on) { serial_ = on; }
  static bool default_serial_cholmod();
  // OpenMP regions of serial CHOLMOD calls run as plain calls so far (all
  // threads): > 0 shows that fehost's GOMP_parallel interposes libgomp's.
  static long plain_regions();

  // Threads for factor() / solve() (default 1).  With n in [kSplitMinN,
  // kSplitMaxN] factor() splits the SPD tangent: partition, orderings and
  // analyses once per pattern (at its first symmetric factor()), the
  // numerical work per factor() on two threads when there are 2 or more and
  // a BLAS that two threads may call at once (concurrent_blas), else the two
  // subdomains in turn.  The split is chosen by n alone, so x does not depend
  // on the thread count or the BLAS's threading (bit-identical) and agrees
  // with the single factor's to round-off.
  // When the split does not fit the pattern (degenerate or unbalanced
  // partition, separator too large) or fails (a subdomain or the Schur
  // complement not positive definite) factor() goes on as without it:
  // CHOLMOD on the whole matrix, then UMFPACK; split_why() says why.
  // The split runs on a team of 2 of the solver's own (fehost::Team, idle
  // between calls); used() says "cholmod" for it too.
  void set_threads(int n) { threads_ = n < 1 ? 1 : n; }
  // -1 (default) as above; 0 never split; 1 split whenever the pattern
  // allows, at any size.
  // Read at the first factor() of each pattern.  The environment variable
  // FEHOST_SPLIT=0 / 1, if set, gives the default (for whole runs, checks).
  void set_split(int mode) { split_mode_ = mode; }
  // automatic split from kSplitMinN to kSplitMaxN equations (above it the
  // single factor's METIS ordering beats the split's CAMD-ordered halves:
  // 999 698 equations, 31 vs 52 Gflop, 2.24 vs 2.37 s a factorisation)
  static constexpr int kSplitMinN = 10000, kSplitMaxN = 300000;
  // the last successful factor() used the split; its separator size (0 if none)
  bool split_used() const;
  int split_separator() const;
  const std::string& split_why() const { return split_why_; }
  // the BLAS CHOLMOD calls may be called by two threads at once: OpenBLAS's
  // pthreads build or a BLAS that is not OpenBLAS; not OpenBLAS's serial build
  // without USE_LOCKING (Debian's libopenblas0-serial) nor its OpenMP build.
  // The first LinearSolver sets OpenBLAS to one thread, process-wide.
  static bool concurrent_blas();
  static std::string blas_name();

  const std::string& why() const { return why_; }
  // the split again (analysed anew) after a tangent that was not positive
  // definite made factor() give it up
  void allow_split();
  // "cholmod", "umfpack" or "cholmod+umfpack": what factor() used so far.
  std::string used() const;
  // CHOLMOD's symbolic analysis: non-zeros of L and flops of one factorisation
  // (with the split: of both subdomain factors, and the dense S)
  double factor_nnz() const { return lnz_; }
  double factor_flops() const { return flops_; }

 private:
  void mirror_pattern();
  bool split_wanted() const;
  struct Impl;
  Impl* m_;
  std::string why_;
  bool not_spd_ = false;
  double lnz_ = 0, flops_ = 0;
  bool serial_ = default_serial_cholmod();
  int threads_ = 1, split_mode_ = default_split_mode();
  static int default_split_mode();
  std::string split_why_;
};

}  // namespace fehost
