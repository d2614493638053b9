// fehost/linsolve.cpp — CHOLMOD / UMFPACK behind LinearSolver.
#include "fehost/linsolve.hpp"

#include <cholmod.h>
#include <umfpack.h>

#include <dlfcn.h>

#include <cmath>
#include <cstring>

namespace fehost {

namespace {

// Debian's CHOLMOD runs small OpenMP regions (per-supernode scatter loops) with
// a team of CHOLMOD_OMP_NUM_THREADS (4) whatever the machine: on 2 cores that
// oversubscribes (futex storms; 20k cutting step: 1.8x the factorisation CPU
// of serial regions), and a team of 2 on a busy 2-core machine spins (10x).  OmpSerial makes the regions of the
// calling thread serial (max-active-levels 0) for the duration of a CHOLMOD
// call.  The libgomp entry points are looked up at run time: a CHOLMOD built
// without OpenMP needs nothing, and fehost needs no -fopenmp.
using get_levels_fn = int (*)();
using set_levels_fn = void (*)(int);
using num_procs_fn = int (*)();
struct Omp {
  get_levels_fn get = nullptr;
  set_levels_fn set = nullptr;
  int procs = 0;
  Omp() {
    get = reinterpret_cast<get_levels_fn>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
    set = reinterpret_cast<set_levels_fn>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
    auto np = reinterpret_cast<num_procs_fn>(dlsym(RTLD_DEFAULT, "omp_get_num_procs"));
    procs = np ? np() : 0;
    if (!get || !set) get = nullptr, set = nullptr;
  }
};
const Omp& omp() {
  static const Omp o;
  return o;
}
struct OmpSerial {
  int saved = -1;
  explicit OmpSerial(bool on) {
    if (!on || !omp().set) return;
    saved = omp().get();
    omp().set(0);
  }
  ~OmpSerial() {
    if (saved >= 0) omp().set(saved);
  }
};

}  // namespace

bool LinearSolver::default_serial_cholmod() {
  return omp().procs < CHOLMOD_OMP_NUM_THREADS;
}

struct LinearSolver::Impl {
  int n = 0;
  const int* Ap = nullptr;
  const int* Ai = nullptr;
  const double* Ax = nullptr;
  // CHOLMOD
  cholmod_common cc;
  cholmod_factor* L = nullptr;
  cholmod_sparse A{};
  bool chol_ok = true;   // false once the tangent was not SPD: stay on UMFPACK
  bool use_chol = false; // what the last factor() used
  bool ever_chol = false, ever_umf = false;
  // UMFPACK
  void* sym = nullptr;
  void* num = nullptr;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];

  Impl() {
    cholmod_start(&cc);
    cc.supernodal = CHOLMOD_SUPERNODAL;
    cc.print = 0;
    cc.error_handler = nullptr;
    umfpack_di_defaults(control);
  }
  ~Impl() { clear(); cholmod_finish(&cc); }
  void clear() {
    if (L) cholmod_free_factor(&L, &cc);
    if (num) umfpack_di_free_numeric(&num);
    if (sym) umfpack_di_free_symbolic(&sym);
    L = nullptr;
    num = sym = nullptr;
  }
};

LinearSolver::LinearSolver() : m_(new Impl) {}
LinearSolver::~LinearSolver() { delete m_; }

void LinearSolver::set_pattern(int n, const int* Ap, const int* Ai) {
  m_->clear();
  m_->n = n;
  m_->Ap = Ap;
  m_->Ai = Ai;
  m_->chol_ok = true;
  m_->use_chol = false;
  std::memset(&m_->A, 0, sizeof m_->A);
  m_->A.nrow = m_->A.ncol = n;
  m_->A.nzmax = n > 0 ? Ap[n] : 0;
  m_->A.p = const_cast<int*>(Ap);
  m_->A.i = const_cast<int*>(Ai);
  m_->A.stype = 1;  // symmetric, upper triangle used (lower entries ignored)
  m_->A.itype = CHOLMOD_INT;
  m_->A.xtype = CHOLMOD_REAL;
  m_->A.dtype = CHOLMOD_DOUBLE;
  m_->A.sorted = 1;
  m_->A.packed = 1;
}

std::string LinearSolver::used() const {
  if (m_->ever_chol && m_->ever_umf) return "cholmod+umfpack";
  if (m_->ever_umf) return "umfpack";
  return "cholmod";
}

bool LinearSolver::factor(const double* Ax, bool symmetric) {
  Impl& s = *m_;
  s.Ax = Ax;
  why_.clear();
  if (s.n == 0) return true;
  if (symmetric && s.chol_ok) {
    s.A.x = const_cast<double*>(Ax);
    if (!s.L) {
      // AMD up to 300k equations: on 2D T3 meshes to 200k equations METIS's
      // orderings save 10-20 % of the flops but no factorisation time (BLAS
      // on small supernodes) and its analysis costs 5-6x AMD's, once per
      // mesh, i.e. per PFEM step (20k-particle step, 39 936 equations:
      // analysis 0.15 -> 0.03 s, numerical factorisation 82 -> 79 ms).
      // Nested dissection (METIS) above that.
      s.cc.nmethods = 1;
      s.cc.method[0].ordering = s.n > 300000 ? CHOLMOD_METIS : CHOLMOD_AMD;
      // larger relaxed supernodes (CHOLMOD's default 4, 16, 48): fewer, bigger
      // BLAS calls; ~25 % faster on 2D T3 meshes for a little more fill
      // (32, 128, 384 and 8, 32, 96 measured slower on the 20k step)
      s.cc.nrelax[0] = 16;
      s.cc.nrelax[1] = 64;
      s.cc.nrelax[2] = 192;
      OmpSerial serial(serial_);
      s.L = cholmod_analyze(&s.A, &s.cc);
      lnz_ = s.cc.lnz;
      flops_ = s.cc.fl;
      if (!s.L) {
        why_ = "CHOLMOD analysis failed (status " + std::to_string(s.cc.status) + ")";
        return false;
      }
    }
    {
      OmpSerial serial(serial_);
      cholmod_factorize(&s.A, s.L, &s.cc);
    }
    if (s.cc.status == CHOLMOD_OK) {
      s.use_chol = s.ever_chol = true;
      return true;
    }
    if (s.cc.status != CHOLMOD_NOT_POSDEF) {
      why_ = "CHOLMOD factorisation failed (status " + std::to_string(s.cc.status) + ")";
      return false;
    }
    s.chol_ok = false;  // indefinite tangent (softening, buckling): LU from now on
  }
  s.use_chol = false;
  s.ever_umf = true;
  if (!s.sym) {
    int st = umfpack_di_symbolic(s.n, s.n, s.Ap, s.Ai, Ax, &s.sym, s.control, s.info);
    if (st != UMFPACK_OK) {
      why_ = "UMFPACK symbolic analysis failed (status " + std::to_string(st) + ")";
      s.sym = nullptr;
      return false;
    }
  }
  if (s.num) umfpack_di_free_numeric(&s.num);
  int st = umfpack_di_numeric(s.Ap, s.Ai, Ax, s.sym, &s.num, s.control, s.info);
  if (st == UMFPACK_WARNING_singular_matrix) {
    why_ = "the tangent matrix is singular (missing BOUNdary conditions: rigid-body motion?)";
    return false;
  }
  if (st != UMFPACK_OK) {
    why_ = "UMFPACK factorisation failed (status " + std::to_string(st) + ")";
    return false;
  }
  return true;
}

bool LinearSolver::solve(const double* b, double* x) {
  Impl& s = *m_;
  if (s.n == 0) return true;
  if (s.use_chol) {
    cholmod_dense B{};
    B.nrow = s.n;
    B.ncol = 1;
    B.nzmax = s.n;
    B.d = s.n;
    B.x = const_cast<double*>(b);
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    OmpSerial serial(serial_);
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, s.L, &B, &s.cc);
    if (!X) {
      why_ = "CHOLMOD solve failed";
      return false;
    }
    std::memcpy(x, X->x, sizeof(double) * s.n);
    cholmod_free_dense(&X, &s.cc);
    return true;
  }
  int st = umfpack_di_solve(UMFPACK_A, s.Ap, s.Ai, s.Ax, x, b, s.num, s.control, s.info);
  if (st != UMFPACK_OK) {
    why_ = "UMFPACK solve failed (status " + std::to_string(st) + ")";
    return false;
  }
  return true;
}

}  // namespace fehost
