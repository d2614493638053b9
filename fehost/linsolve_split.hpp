// fehost/linsolve_split.hpp — CHOLMOD on two subdomains at once: one level of
// nested dissection behind LinearSolver (internal; the algorithm and its
// measurements are in fehost/README.md, "Linear solver").
//
// With the separator s last, K = [A11 0 B1; 0 A22 B2; B1' B2' C].  Each
// M_i = [A_ii B_i; B_i' C] (a principal submatrix of K: SPD when K is) is
// factorised by CHOLMOD with the separator ordered last, M_i = L_i L_i',
// whose trailing block Lss_i has Lss_i Lss_i' = C - B_i' A_ii^-1 B_i, so the
// Schur complement is S = Lss_1 Lss_1' + Lss_2 Lss_2' - C (dense, LAPACK).
// The two subdomains run on two threads when there are two, else one after
// the other: the same operations either way, so x is bit-identical.
#pragma once
#include <cholmod.h>

#include <memory>
#include <string>
#include <vector>

namespace fehost {
class Team;
namespace detail {

// CHOLMOD as LinearSolver's single factor and the split's parts use it
// (linsolve.cpp): cholmod_start, supernodal, quiet, relaxed supernodes.
void start_cholmod(cholmod_common& cc);
// CHOLMOD's view of an n x n CSC matrix (rows sorted) read by its upper
// triangle; x null: the pattern only.  And of a vector of n.
cholmod_sparse csc_view(int n, int* p, int* i, double* x);
cholmod_dense dense_view(double* x, int n);
// The lower triangle of P K P' (position k holds dof perm[k]) from the
// entries with row <= column of an n x n CSC K, rows sorted; entry t of it
// is K's entry src[t].
void lower_permuted(int n, const int* Ap, const int* Ai, const std::vector<int>& perm, std::vector<int>& p,
                    std::vector<int>& i, std::vector<int>& src);

// While alive, the calling thread's CHOLMOD OpenMP regions run as plain calls
// (linsolve.cpp, GOMP_parallel).
struct OmpSerialScope {
  bool on;
  explicit OmpSerialScope(bool on_);
  ~OmpSerialScope();
};

// The BLAS in the process, once: OpenBLAS is set to one thread of its own
// (openblas_set_num_threads, looked up at run time) and concurrent() says
// whether two threads may call it at once (see linsolve_split.cpp).
struct BlasInfo {
  bool concurrent = false;
  bool dense = false;  // dpotrf_ / dpotrs_ / dlauum_ / dtrmv_ found
  std::string name;    // openblas_get_config() or "unknown BLAS"
};
const BlasInfo& blas_info();

// Vertex bisection of the graph of an n x n CSC pattern (entries with row <
// column read, in both directions; others ignored): where[v] = 0 or 1 (the
// sides, no edge between them) or 2 (the separator); returns the separator
// size.  The level structure of a breadth-first search from a
// pseudo-peripheral vertex (George-Liu; one per connected component, the
// components' levels in a row); the separator one level: of those leaving
// both sides >= 0.47 n and at most 1.25x the smallest such, the most
// balanced, else the median level; less its vertices with no neighbour on
// one side (they join the other).  With perpendicular, on a connected graph,
// also three splits by differences of distances from two peripheral
// vertices (straight across a square, where a level runs along a
// diagonal): the smallest separator leaving both sides >= 0.47 n wins.
// Deterministic and without global state (unlike METIS's bisection, whose
// random-number state is process-wide): two threads may bisect at once.
int level_bisect(int n, const int* Ap, const int* Ai, int* where, bool perpendicular = true);

class SplitCholesky {
 public:
  SplitCholesky();
  ~SplitCholesky();
  SplitCholesky(const SplitCholesky&) = delete;
  SplitCholesky& operator=(const SplitCholesky&) = delete;

  // Symbolic work for an upper-triangle-read CSC pattern (rows <= column
  // used): bisection (level_bisect), the two orderings and analyses.  false with why when
  // the split does not fit (degenerate partition, large separator, ...).
  bool analyze(int n, const int* Ap, const int* Ai, Team* team, bool serial, std::string& why);
  // 0: factorised; 1: a subdomain or S not positive definite; -1: other failure
  int factor(const double* Ax, Team* team, bool serial, std::string& why);
  bool solve(const double* b, double* x, Team* team, bool serial, std::string& why);
  void clear();

  int separator() const { return ns_; }
  int part_size(int i) const;
  double lnz() const;    // both subdomain factors (Lss counted in each)
  double flops() const;  // both factorisations + the dense S
 private:
  struct Part;
  int n_ = 0, ns_ = 0;
  std::vector<int> sep_;                    // separator dofs, ascending
  std::vector<int> c_src_, c_pos_;          // C's entries: S position (lower) from Ax[c_src_]
  std::vector<double> S_;                   // ns x ns, column-major, lower Cholesky factor
  std::vector<double> rs_;                  // separator right-hand side / x_s
  std::unique_ptr<Part> part_[2];
};

}  // namespace detail
}  // namespace fehost
