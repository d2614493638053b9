// fehost/linsolve.cpp — CHOLMOD / UMFPACK behind LinearSolver.
#include "fehost/linsolve.hpp"

#include "fehost/linsolve_split.hpp"
#include "fehost/team.hpp"

#include <cholmod.h>
#include <umfpack.h>

#include <dlfcn.h>
#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace fehost {

namespace {

// Debian's CHOLMOD runs small OpenMP regions (per-supernode clear and scatter
// loops, ~5 000 per factorisation of a 20k-particle step) with a team of
// CHOLMOD_OMP_NUM_THREADS (4) whatever the machine: on 2 cores that
// oversubscribes (futex storms; 1.8x the factorisation CPU of serial regions).
// Serialising the regions through libgomp (max-active-levels 0) still costs a
// futex wake-up system call per region barrier (77 000 per 8 factorisations:
// a third of the factorisation time on this VM).  So while an OmpSerialScope is alive,
// the calling thread's regions run as plain calls: GOMP_parallel below
// interposes libgomp's (the executable's symbol wins) and calls the outlined
// loop body once; CHOLMOD splits its static loops with omp_get_num_threads() /
// omp_get_thread_num(), which outside any team are 1 and 0, so that call does
// the whole loop.  Every other region (other threads, other libraries, or a
// caller already inside a team) goes to libgomp unchanged.  The libgomp entry
// points are looked up at run time: fehost needs no -fopenmp.
using gomp_parallel_fn = void (*)(void (*)(void*), void*, unsigned, unsigned);
using int_fn = int (*)();
struct Omp {
  gomp_parallel_fn parallel = nullptr;  // libgomp's GOMP_parallel
  int_fn num_threads = nullptr;
  int procs = 0;
  Omp() {
    parallel = reinterpret_cast<gomp_parallel_fn>(dlsym(RTLD_NEXT, "GOMP_parallel"));
    num_threads = reinterpret_cast<int_fn>(dlsym(RTLD_DEFAULT, "omp_get_num_threads"));
    auto np = reinterpret_cast<int_fn>(dlsym(RTLD_DEFAULT, "omp_get_num_procs"));
    procs = np ? np() : 0;
  }
};
const Omp& omp() {
  static const Omp o;
  return o;
}
thread_local int t_serial = 0;  // OmpSerialScope depth of this thread
std::atomic<long> g_plain_regions{0};

// SuiteSparse's memory.  CHOLMOD allocates the factor's values anew for every
// pattern, i.e. every PFEM step (20k particles: ~40 MB); glibc maps blocks
// above 32 MiB (its largest M_MMAP_THRESHOLD) fresh from the kernel, and the
// first touch of each 4 KiB page faults (10-18 us on this VM; 10 000 faults
// per 20k step).  UMFPACK's numeric workspace is the same.  So SuiteSparse's
// blocks of kBig and more come from here: mapped in 2 MiB multiples with
// transparent huge pages where the kernel offers them (madvise), kept after
// free (the kCached largest; those smaller than a request none fits are
// returned) and handed out again to a request they fit.
// Smaller blocks go to malloc.  Installed once, never removed; a block
// malloc'ed before (unknown here) is passed to free / realloc unchanged.
class BlockCache {
 public:
  static constexpr size_t kBig = size_t(1) << 20, kHuge = size_t(2) << 20;
  static constexpr size_t kCached = 6;

  void* get(size_t n, bool zero) {
    {
      std::lock_guard<std::mutex> g(mu_);
      size_t best = free_.size();
      for (size_t k = 0; k < free_.size(); ++k) {  // the smallest that fits, not more than 2x too big
        const size_t c = free_[k].cap;
        if (c >= n && c <= 2 * n + kHuge && (best == free_.size() || c < free_[best].cap)) best = k;
      }
      if (best < free_.size()) {
        const Block b = free_[best];
        free_.erase(free_.begin() + best);
        live_[b.p] = b.cap;
        if (zero) std::memset(b.p, 0, n);
        return b.p;
      }
      // a miss: the kept blocks smaller than n are left behind by a growing
      // problem; return them rather than keep them beside the new one
      for (size_t k = free_.size(); k-- > 0;)
        if (free_[k].cap < n) {
          munmap(free_[k].p, free_[k].cap);
          free_.erase(free_.begin() + k);
        }
    }
    const size_t cap = (n + kHuge - 1) / kHuge * kHuge;
    void* p = mmap(nullptr, cap, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return nullptr;
    madvise(p, cap, MADV_HUGEPAGE);  // fresh pages are zero: calloc needs no memset
    std::lock_guard<std::mutex> g(mu_);
    live_[p] = cap;
    return p;
  }
  // false: p is not a block of ours
  bool put(void* p) {
    std::lock_guard<std::mutex> g(mu_);
    auto it = live_.find(p);
    if (it == live_.end()) return false;
    free_.push_back({p, it->second});
    live_.erase(it);
    if (free_.size() > kCached) {
      auto small = std::min_element(free_.begin(), free_.end(),
                                    [](const Block& a, const Block& b) { return a.cap < b.cap; });
      munmap(small->p, small->cap);
      free_.erase(small);
    }
    return true;
  }
  // capacity of a live block of ours, 0 if p is not one
  size_t capacity(void* p) {
    std::lock_guard<std::mutex> g(mu_);
    auto it = live_.find(p);
    return it == live_.end() ? 0 : it->second;
  }

 private:
  struct Block {
    void* p;
    size_t cap;
  };
  std::mutex mu_;
  std::unordered_map<void*, size_t> live_;
  std::vector<Block> free_;
};
BlockCache& blocks() {
  static BlockCache* c = new BlockCache;  // never destroyed: SuiteSparse may free at exit
  return *c;
}
void* ss_malloc(size_t n) { return n >= BlockCache::kBig ? blocks().get(n, false) : std::malloc(n); }
void* ss_calloc(size_t k, size_t n) {
  if (n && k > SIZE_MAX / n) return nullptr;
  return k * n >= BlockCache::kBig ? blocks().get(k * n, true) : std::calloc(k, n);
}
void ss_free(void* p) {
  if (p && !blocks().put(p)) std::free(p);
}
void* ss_realloc(void* p, size_t n) {
  if (!p) return ss_malloc(n);
  const size_t cap = blocks().capacity(p);
  if (!cap && n < BlockCache::kBig) return std::realloc(p, n);
  if (cap >= n) return p;
  void* q = ss_malloc(n);
  if (!q) return nullptr;  // p stays valid, as realloc's contract says
  std::memcpy(q, p, std::min(n, cap ? cap : malloc_usable_size(p)));
  ss_free(p);
  return q;
}
void use_block_cache() {
  static const bool once = [] {
    SuiteSparse_config.malloc_func = ss_malloc;
    SuiteSparse_config.calloc_func = ss_calloc;
    SuiteSparse_config.realloc_func = ss_realloc;
    SuiteSparse_config.free_func = ss_free;
    return true;
  }();
  (void)once;
}

}  // namespace

namespace detail {
OmpSerialScope::OmpSerialScope(bool on_) : on(on_) { t_serial += on; }
OmpSerialScope::~OmpSerialScope() { t_serial -= on; }

void start_cholmod(cholmod_common& cc) {
  cholmod_start(&cc);
  cc.supernodal = CHOLMOD_SUPERNODAL;
  cc.print = 0;
  cc.error_handler = nullptr;
  // larger relaxed supernodes (CHOLMOD's default 4, 16, 48): fewer, bigger
  // BLAS calls; ~25 % faster on 2D T3 meshes for a little more fill
  // (32, 128, 384 and 8, 32, 96 measured slower on the 20k step)
  cc.nrelax[0] = 16;
  cc.nrelax[1] = 64;
  cc.nrelax[2] = 192;
}

cholmod_sparse csc_view(int n, int* p, int* i, double* x) {
  cholmod_sparse A{};
  A.nrow = A.ncol = n;
  A.nzmax = p[n];
  A.p = p;
  A.i = i;
  A.x = x;
  A.stype = 1;
  A.itype = CHOLMOD_INT;
  A.xtype = x ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

cholmod_dense dense_view(double* x, int n) {
  cholmod_dense B{};
  B.nrow = n;
  B.ncol = 1;
  B.nzmax = n;
  B.d = n;
  B.x = x;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  return B;
}

// Entries to buckets by new row (the larger index), then in bucket order
// into their new columns: the rows of each column arrive sorted.
void lower_permuted(int n, const int* Ap, const int* Ai, const std::vector<int>& perm, std::vector<int>& p,
                    std::vector<int>& i, std::vector<int>& src) {
  std::vector<int> ip(n), rp(n + 1, 0);
  p.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) ip[perm[k]] = k;
  for (int c = 0; c < n; ++c)
    for (int k = Ap[c]; k < Ap[c + 1]; ++k)
      if (Ai[k] <= c) {
        const int a = ip[Ai[k]], b = ip[c];
        ++rp[std::max(a, b) + 1], ++p[std::min(a, b) + 1];
      }
  for (int r = 0; r < n; ++r) rp[r + 1] += rp[r], p[r + 1] += p[r];
  const size_t nz = p[n];
  std::vector<int> rc(nz), rs(nz), next(rp.begin(), rp.end() - 1);
  for (int c = 0; c < n; ++c)
    for (int k = Ap[c]; k < Ap[c + 1]; ++k)
      if (Ai[k] <= c) {
        const int a = ip[Ai[k]], b = ip[c], t = next[std::max(a, b)]++;
        rc[t] = std::min(a, b), rs[t] = k;
      }
  i.assign(nz, 0);
  src.assign(nz, 0);
  next.assign(p.begin(), p.end() - 1);
  for (int r = 0; r < n; ++r)
    for (int t = rp[r]; t < rp[r + 1]; ++t) {
      const int d = next[rc[t]]++;
      i[d] = r, src[d] = rs[t];
    }
}
}  // namespace detail

long LinearSolver::plain_regions() { return g_plain_regions.load(); }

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
  cholmod_sparse A{}, LA{};
  bool chol_ok = true;   // false once the tangent was not SPD: stay on UMFPACK
  bool use_chol = false; // what the last factor() used
  bool ever_chol = false, ever_umf = false;
  bool upper_only = false;
  // the split (linsolve_split.hpp): tried once per pattern, on while it works
  detail::SplitCholesky split;
  bool split_tried = false, split_on = false, use_split = false;
  bool split_failed = false;  // the split was given up for a tangent that was not SPD
  std::unique_ptr<Team> team;  // 2 threads for the split's subdomains
  // UMFPACK on an upper-only pattern: both triangles, entry k from Ax[from[k]]
  std::vector<int> fp, fi, from;
  std::vector<double> fx;
  // CHOLMOD's single factor: K permuted by its ordering (position k holds
  // dof perm[k]), lower triangle, entry k from Ax[lsrc[k]]; L of it with the
  // natural ordering (A is its view), and x / b in that order
  std::vector<int> perm, lp, li, lsrc;
  std::vector<double> lx, pb;
  // UMFPACK
  void* sym = nullptr;
  void* num = nullptr;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];

  Impl() {
    detail::start_cholmod(cc);
    umfpack_di_defaults(control);
  }
  ~Impl() { clear(); cholmod_finish(&cc); }
  void clear() {
    split.clear();
    split_tried = split_on = use_split = false;
    if (L) cholmod_free_factor(&L, &cc);
    if (num) umfpack_di_free_numeric(&num);
    if (sym) umfpack_di_free_symbolic(&sym);
    L = nullptr;
    num = sym = nullptr;
  }
};

LinearSolver::LinearSolver() : m_((use_block_cache(), detail::blas_info(), new Impl)) {}
LinearSolver::~LinearSolver() { delete m_; }

void LinearSolver::set_pattern(int n, const int* Ap, const int* Ai, bool upper_only) {
  m_->clear();
  m_->upper_only = upper_only;
  m_->fp.clear(), m_->fi.clear(), m_->from.clear(), m_->fx.clear();
  m_->n = n;
  m_->Ap = Ap;
  m_->Ai = Ai;
  m_->chol_ok = true;
  m_->use_chol = false;
}

// Both triangles of the upper-only pattern, rows sorted, for UMFPACK.
void LinearSolver::mirror_pattern() {
  Impl& s = *m_;
  std::vector<int> cnt(s.n + 1, 0);
  for (int c = 0; c < s.n; ++c)
    for (int k = s.Ap[c]; k < s.Ap[c + 1]; ++k) {
      ++cnt[c + 1];
      if (s.Ai[k] != c) ++cnt[s.Ai[k] + 1];  // (c, r) mirrored into column r
    }
  for (int c = 0; c < s.n; ++c) cnt[c + 1] += cnt[c];
  s.fp = cnt;
  s.fi.resize(cnt[s.n]);
  s.from.resize(cnt[s.n]);
  s.fx.resize(cnt[s.n]);
  // columns in increasing order: column j gets its own rows (<= j, sorted)
  // when j comes, the mirrored rows (> j) afterwards in increasing order
  std::vector<int> next(cnt.begin(), cnt.end() - 1);
  for (int j = 0; j < s.n; ++j)
    for (int k = s.Ap[j]; k < s.Ap[j + 1]; ++k) {
      const int i = s.Ai[k];  // (i, j), i <= j
      s.fi[next[j]] = i, s.from[next[j]++] = k;
      if (i != j) s.fi[next[i]] = j, s.from[next[i]++] = k;
    }
}

int LinearSolver::default_split_mode() {
  const char* e = std::getenv("FEHOST_SPLIT");
  return e && *e ? (std::atoi(e) > 0 ? 1 : 0) : -1;
}

bool LinearSolver::split_wanted() const {
  if (split_mode_ == 0) return false;
  if (split_mode_ > 0) return true;
  return m_->n >= kSplitMinN && m_->n <= kSplitMaxN;  // not threads_: the same x on any thread count
}

bool LinearSolver::split_used() const { return m_->use_split; }
int LinearSolver::split_separator() const { return m_->split_on ? m_->split.separator() : 0; }
bool LinearSolver::concurrent_blas() { return detail::blas_info().concurrent; }
std::string LinearSolver::blas_name() { return detail::blas_info().name; }

void LinearSolver::allow_split() {
  if (m_->split_failed) m_->split_tried = m_->split_failed = false;
}

std::string LinearSolver::used() const {
  if (m_->ever_chol && m_->ever_umf) return "cholmod+umfpack";
  if (m_->ever_umf) return "umfpack";
  return "cholmod";
}

bool LinearSolver::factor(const double* Ax, bool symmetric, bool lu_if_not_spd) {
  Impl& s = *m_;
  s.Ax = Ax;
  why_.clear();
  not_spd_ = false;
  if (s.n == 0) return true;
  s.use_split = false;
  if (symmetric && s.chol_ok) {
    // symmetric, upper triangle used (lower entries ignored)
    s.A = detail::csc_view(s.n, const_cast<int*>(s.Ap), const_cast<int*>(s.Ai), const_cast<double*>(Ax));
    if (!s.split_tried && !s.L && split_wanted()) {
      s.split_tried = true;
      if (threads_ >= 2 && detail::blas_info().concurrent && !s.team) s.team = std::make_unique<Team>(2);
      std::string w;
      s.split_on = s.split.analyze(s.n, s.Ap, s.Ai, s.team.get(), serial_, w);
      split_why_ = s.split_on ? "" : w;
      if (s.split_on) lnz_ = s.split.lnz(), flops_ = s.split.flops();
    }
    if (s.split_on) {
      std::string w;
      const int st = s.split.factor(Ax, s.team.get(), serial_, w);
      if (st == 0) {
        s.use_chol = s.ever_chol = s.use_split = true;
        return true;
      }
      // not positive definite or failed: the single factor decides (CHOLMOD, then UMFPACK)
      split_why_ = w;
      s.split_on = false;
      s.split_failed = true;
      s.split.clear();
    }
    if (!s.L) {
      // AMD up to 300k equations: on 2D T3 meshes to 200k equations METIS's
      // orderings save 10-20 % of the flops but no factorisation time (BLAS
      // on small supernodes) and its analysis costs 5-6x AMD's, once per
      // mesh, i.e. per PFEM step (20k-particle step, 39 936 equations:
      // analysis 0.15 -> 0.03 s, numerical factorisation 82 -> 79 ms).
      // Nested dissection (METIS) above that.
      s.cc.nmethods = 1;
      s.cc.method[0].ordering = s.n > 300000 ? CHOLMOD_METIS : CHOLMOD_AMD;
      detail::OmpSerialScope serial(serial_);
      cholmod_factor* L0 = cholmod_analyze(&s.A, &s.cc);
      if (!L0) {
        why_ = "CHOLMOD analysis failed (status " + std::to_string(s.cc.status) + ")";
        return false;
      }
      // K permuted by L0's ordering, its lower triangle, factorised with L0
      // relabelled as of the natural ordering (its symbolic factor is that
      // of the permuted matrix: the ordering is postordered): CHOLMOD's
      // supernodal factorisation then reads it without the transpose it
      // makes of an upper triangle or a permutation in every factorisation
      int* P0 = static_cast<int*>(L0->Perm);
      s.perm.assign(P0, P0 + s.n);
      for (int k = 0; k < s.n; ++k) P0[k] = k;
      if (L0->IPerm)
        for (int k = 0; k < s.n; ++k) static_cast<int*>(L0->IPerm)[k] = k;
      L0->ordering = CHOLMOD_NATURAL;
      s.L = L0;
      lnz_ = s.cc.lnz;
      flops_ = s.cc.fl;
      detail::lower_permuted(s.n, s.Ap, s.Ai, s.perm, s.lp, s.li, s.lsrc);
      s.lx.assign(s.lsrc.size(), 0.0);
      s.pb.assign(s.n, 0.0);
      s.LA = detail::csc_view(s.n, s.lp.data(), s.li.data(), s.lx.data());
      s.LA.stype = -1;
    }
    {
      for (size_t k = 0; k < s.lsrc.size(); ++k) s.lx[k] = Ax[s.lsrc[k]];
      detail::OmpSerialScope serial(serial_);
      cholmod_factorize(&s.LA, s.L, &s.cc);
    }
    if (s.cc.status == CHOLMOD_OK) {
      s.use_chol = s.ever_chol = true;
      return true;
    }
    if (s.cc.status != CHOLMOD_NOT_POSDEF) {
      why_ = "CHOLMOD factorisation failed (status " + std::to_string(s.cc.status) + ")";
      return false;
    }
    if (!lu_if_not_spd) {
      not_spd_ = true;
      why_ = "the tangent is not positive definite";
      return false;
    }
    s.chol_ok = false;  // indefinite tangent (softening, buckling): LU from now on
  }
  s.use_chol = false;
  s.ever_umf = true;
  const int *Ap = s.Ap, *Ai = s.Ai;
  if (s.upper_only) {
    if (!symmetric) {
      why_ = "an unsymmetric matrix on an upper-triangle pattern";
      return false;
    }
    if (s.fp.empty()) mirror_pattern();
    for (size_t k = 0; k < s.from.size(); ++k) s.fx[k] = Ax[s.from[k]];
    Ap = s.fp.data(), Ai = s.fi.data(), Ax = s.fx.data();
    s.Ax = Ax;
  }
  if (!s.sym) {
    int st = umfpack_di_symbolic(s.n, s.n, Ap, Ai, Ax, &s.sym, s.control, s.info);
    if (st != UMFPACK_OK) {
      why_ = "UMFPACK symbolic analysis failed (status " + std::to_string(st) + ")";
      s.sym = nullptr;
      return false;
    }
  }
  if (s.num) umfpack_di_free_numeric(&s.num);
  int st = umfpack_di_numeric(Ap, Ai, Ax, s.sym, &s.num, s.control, s.info);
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
  if (s.use_split) {
    if (!s.split.solve(b, x, s.team.get(), serial_, why_)) return false;
    return true;
  }
  if (s.use_chol) {
    for (int k = 0; k < s.n; ++k) s.pb[k] = b[s.perm[k]];
    cholmod_dense B = detail::dense_view(s.pb.data(), s.n);
    detail::OmpSerialScope serial(serial_);
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, s.L, &B, &s.cc);
    if (!X) {
      why_ = "CHOLMOD solve failed";
      return false;
    }
    const double* w = static_cast<const double*>(X->x);
    for (int k = 0; k < s.n; ++k) x[s.perm[k]] = w[k];
    cholmod_free_dense(&X, &s.cc);
    return true;
  }
  const bool mirrored = s.upper_only;
  int st = umfpack_di_solve(UMFPACK_A, mirrored ? s.fp.data() : s.Ap, mirrored ? s.fi.data() : s.Ai, s.Ax, x, b,
                            s.num, s.control, s.info);
  if (st != UMFPACK_OK) {
    why_ = "UMFPACK solve failed (status " + std::to_string(st) + ")";
    return false;
  }
  return true;
}

}  // namespace fehost

// OpenMP 4 entry point of a `#pragma omp parallel` region (see OmpSerialScope).
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  const auto& o = fehost::omp();
  if (!o.parallel || (fehost::t_serial > 0 && (!o.num_threads || o.num_threads() == 1))) {
    fehost::g_plain_regions.fetch_add(1, std::memory_order_relaxed);
    fn(data);
    return;
  }
  if (fehost::t_serial > 0) num_threads = 1;  // inside a caller's team: a serial nested region
  o.parallel(fn, data, num_threads, flags);
}
