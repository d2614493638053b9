// fehost/linsolve_split.cpp — see linsolve_split.hpp.
#include "fehost/linsolve_split.hpp"

#include <cholmod.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstring>

#include "fehost/team.hpp"

namespace fehost {
namespace detail {

namespace {

// Fortran BLAS / LAPACK, looked up at run time (CHOLMOD brought them into the
// process; fehost links no BLAS of its own).
using potrf_fn = void (*)(const char*, const int*, double*, const int*, int*, size_t);
using potrs_fn = void (*)(const char*, const int*, const int*, const double*, const int*, double*, const int*,
                          int*, size_t);
using lauum_fn = void (*)(const char*, const int*, double*, const int*, int*, size_t);
using trmv_fn = void (*)(const char*, const char*, const char*, const int*, const double*, const int*, double*,
                         const int*, size_t, size_t, size_t);
struct Dense {
  potrf_fn potrf = nullptr;
  potrs_fn potrs = nullptr;
  lauum_fn lauum = nullptr;
  trmv_fn trmv = nullptr;
};
Dense g_dense;

// A separator larger than this (or than n / 4) is not worth a dense S.
constexpr int kMaxSeparator = 2000;

// f(0) and f(1): on the team's two threads when it has them, else in order.
template <class F>
void both(Team* team, F&& f) {
  if (team && team->size() >= 2) {
    team->run([&](int t) {
      if (t < 2) f(t);
    });
  } else {
    f(0);
    f(1);
  }
}

// CSC with sorted rows from (row, column, source) triples: a counting sort
// by row, then a stable one by column.
void sorted_csc(int m, const std::vector<int>& e, std::vector<int>& p, std::vector<int>& i, std::vector<int>& src) {
  const size_t nz = e.size() / 3;
  std::vector<int> rp(m + 1, 0), byrow(nz);
  for (size_t t = 0; t < nz; ++t) ++rp[e[3 * t] + 1];
  for (int r = 0; r < m; ++r) rp[r + 1] += rp[r];
  for (size_t t = 0; t < nz; ++t) byrow[rp[e[3 * t]]++] = (int)t;
  p.assign(m + 1, 0);
  for (size_t t = 0; t < nz; ++t) ++p[e[3 * t + 1] + 1];
  for (int c = 0; c < m; ++c) p[c + 1] += p[c];
  std::vector<int> next(p.begin(), p.end() - 1);
  i.assign(nz, 0);
  src.assign(nz, 0);
  for (size_t u = 0; u < nz; ++u) {
    const int t = byrow[u];
    const int dst = next[e[3 * t + 1]]++;
    i[dst] = e[3 * t];
    src[dst] = e[3 * t + 2];
  }
}

// Connected components of the graph of K (entries read in both directions),
// the largest first, each to the lighter side: true if both sides get n / 8.
bool split_components(int n, const int* Ap, const int* Ai, std::vector<int>& where) {
  std::vector<int> head(n, -1), comp(n, -1);
  {  // union-find over the entries
    for (int c = 0; c < n; ++c) head[c] = c;
    auto find = [&](int a) {
      while (head[a] != a) a = head[a] = head[head[a]];
      return a;
    };
    for (int c = 0; c < n; ++c)
      for (int k = Ap[c]; k < Ap[c + 1]; ++k) {
        const int a = find(Ai[k]), b = find(c);
        if (a != b) head[std::max(a, b)] = std::min(a, b);
      }
    for (int c = 0; c < n; ++c) comp[c] = find(c);
  }
  std::vector<int> size(n, 0);
  for (int c = 0; c < n; ++c) ++size[comp[c]];
  std::vector<int> roots;
  for (int c = 0; c < n; ++c)
    if (comp[c] == c) roots.push_back(c);
  if (roots.size() < 2) return false;
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) { return size[a] > size[b]; });
  int side_n[2] = {0, 0};
  std::vector<int> side(n, 0);
  for (int r : roots) {
    const int s = side_n[1] < side_n[0];
    side[r] = s;
    side_n[s] += size[r];
  }
  if (std::min(side_n[0], side_n[1]) < n / 8) return false;
  for (int c = 0; c < n; ++c) where[c] = side[comp[c]];
  return true;
}

}  // namespace

int level_bisect(int n, const int* Ap, const int* Ai, int* where, bool perpendicular) {
  if (n <= 0) return 0;
  // the graph: adjacency lists, each ascending
  std::vector<int> xadj(n + 1, 0);
  for (int c = 0; c < n; ++c)
    for (int k = Ap[c]; k < Ap[c + 1]; ++k)
      if (Ai[k] < c) ++xadj[Ai[k] + 1], ++xadj[c + 1];
  for (int v = 0; v < n; ++v) xadj[v + 1] += xadj[v];
  std::vector<int> adj(xadj[n]), pos(xadj.begin(), xadj.end() - 1);
  for (int c = 0; c < n; ++c)  // the lower neighbours first, then the upper ones
    for (int k = Ap[c]; k < Ap[c + 1]; ++k)
      if (Ai[k] < c) adj[pos[c]++] = Ai[k];
  for (int c = 0; c < n; ++c)
    for (int k = Ap[c]; k < Ap[c + 1]; ++k)
      if (Ai[k] < c) adj[pos[Ai[k]]++] = c;
  auto deg = [&](int v) { return xadj[v + 1] - xadj[v]; };
  // breadth-first search from root over its component: q[0, nq) in visit
  // order, lev[v] its level (-1 for vertices not reached), start[l] q's
  // first vertex of level l; two of them, the best so far and a trial
  struct Bfs {
    std::vector<int> lev, q, start;
    int nq = 0;
    int levels() const { return (int)start.size(); }
  } bfs[3];
  for (int t = 0; t < 2; ++t) bfs[t].lev.assign(n, -1), bfs[t].q.resize(n);
  const int* xa = xadj.data();
  const int* aj = adj.data();
  auto search = [&](Bfs& t, int root) {
    int* lev = t.lev.data();
    int* q = t.q.data();
    for (int h = 0; h < t.nq; ++h) lev[q[h]] = -1;
    q[0] = root;
    int nq = 1;
    t.start.assign(1, 0);
    lev[root] = 0;
    for (int h = 0, l = 0; h < nq; ++h) {
      const int v = q[h];
      if (lev[v] > l) t.start.push_back(h), l = lev[v];
      const int lv = l + 1;
      for (int k = xa[v]; k < xa[v + 1]; ++k) {
        const int w = aj[k];
        if (lev[w] < 0) lev[w] = lv, q[nq++] = w;
      }
    }
    t.nq = nq;
  };
  std::vector<int> level(n, -1), count;  // level over all components, in a row
  Bfs* last = nullptr;  // the last component's level structure
  int ncomp = 0;
  for (int s = 0; s < n; ++s) {
    if (level[s] >= 0) continue;
    ++ncomp;
    Bfs *best = &bfs[0], *trial = &bfs[1];
    // the root: of least degree in the component, lowest index first; the
    // graph's if its search reaches all (connected: one search saved)
    int root = s;
    if (s == 0) {
      for (int v = 1; v < n; ++v)
        if (deg(v) < deg(root)) root = v;
      search(*best, root);
    }
    if (s > 0 || best->nq < n) {
      search(*trial, s);
      root = s;
      for (int h = 0; h < trial->nq; ++h) {
        const int v = trial->q[h];
        if (deg(v) < deg(root) || (deg(v) == deg(root) && v < root)) root = v;
      }
      search(*best, root);
    }
    for (int it = 0; it < 8; ++it) {  // George-Liu: to the last level's least-degree vertex while that goes further
      const std::vector<int>& q = best->q;
      int x = q[best->start.back()];
      for (int h = best->start.back(); h < best->nq; ++h)
        if (deg(q[h]) < deg(x)) x = q[h];
      search(*trial, x);
      if (trial->levels() <= best->levels()) break;
      std::swap(best, trial);
    }
    const int off = (int)count.size();
    count.resize(off + best->levels(), 0);
    for (int h = 0; h < best->nq; ++h) {
      const int v = best->q[h];
      level[v] = off + best->lev[v], ++count[off + best->lev[v]];
    }
    last = best;
  }
  // the separator level: of the levels leaving both sides 0.47 n, those at
  // most 1.25x the smallest, the most balanced of them (the larger side's
  // factorisation is the wall time; 25 % more separator costs less);
  // none: the median level
  const int nl = (int)count.size();
  std::vector<int> below(nl + 1, 0);
  for (int l = 0; l < nl; ++l) below[l + 1] = below[l] + count[l];
  auto larger = [&](int l) { return std::max(below[l], n - below[l + 1]); };
  auto fits = [&](int l) { return std::min(below[l], n - below[l + 1]) >= 0.47 * n; };
  int minc = n + 1;
  for (int l = 0; l < nl; ++l)
    if (fits(l)) minc = std::min(minc, count[l]);
  int best = -1;
  for (int l = 0; l < nl; ++l)
    if (fits(l) && 4 * count[l] <= 5 * minc && (best < 0 || larger(l) < larger(best))) best = l;
  if (best < 0) {
    best = 0;
    while (best + 1 < nl && 2 * below[best + 1] < n) ++best;
  }
  for (int v = 0; v < n; ++v) where[v] = level[v] < best ? 0 : level[v] > best ? 1 : 2;
  // a separator vertex with no neighbour on one side joins the other side
  auto settle = [&](int* w, int v) {
    bool side[2] = {false, false};
    for (int k = xadj[v]; k < xadj[v + 1]; ++k)
      if (w[adj[k]] < 2) side[w[adj[k]]] = true;
    if (!side[1])
      w[v] = 0;
    else if (!side[0])
      w[v] = 1;
    return side[0] && side[1];
  };
  int ns = 0;
  for (int v = 0; v < n; ++v)
    if (where[v] == 2) ns += settle(where, v);
  if (!perpendicular || ncomp != 1 || n < 64) return ns;
  // A level from a corner of a square runs along a diagonal.  Three more
  // candidates on a connected graph: with A the root above, B the
  // least-degree vertex of A's median level and D of B's last level (for a
  // square: corners in the perpendicular direction), the vertices in the
  // order of dist(X, v) - dist(Y, v) for (X, Y) = (A, B), (A, D), (B, D),
  // split between two values nearest n / 2, and the separator the smaller
  // of the two sides' vertices next to the other (straight across a square).
  // The smallest separator leaving both sides 0.47 n wins, the level on a
  // tie.  100k / 200k-dof square blocks: 1.6 / 4.9 instead of 2.6 / 7.3 Gflop
  // a factorisation; the 20k cutting step's strip keeps its level.
  const Bfs& a = *last;
  Bfs& o = last == &bfs[0] ? bfs[1] : bfs[0];
  Bfs& d = bfs[2];
  auto least_degree = [&](const Bfs& t, int l) {
    const int h1 = t.start[l], h2 = l + 1 < t.levels() ? t.start[l + 1] : t.nq;
    int x = t.q[h1];
    for (int h = h1; h < h2; ++h)
      if (deg(t.q[h]) < deg(x) || (deg(t.q[h]) == deg(x) && t.q[h] < x)) x = t.q[h];
    return x;
  };
  std::vector<int> wf(n), fv(n), order(n), bucket, sv;
  auto candidate = [&](const Bfs& x, const Bfs& y) {
    const int lo = -y.levels(), nb = x.levels() - lo + 1;
    bucket.assign(nb + 1, 0);
    for (int v = 0; v < n; ++v) fv[v] = x.lev[v] - y.lev[v], ++bucket[fv[v] - lo + 1];
    for (int b = 0; b < nb; ++b) bucket[b + 1] += bucket[b];
    for (int v = 0; v < n; ++v) order[bucket[fv[v] - lo]++] = v;
    // order[0, h0) side 0: the boundary between two values of f nearest n / 2
    int h0 = -1;
    for (int e = 0, m = (n + 1) / 2; h0 < 0 && (m - e > 0 || m + e < n); ++e)
      for (int h : {m - e, m + e})
        if (h0 < 0 && h > 0 && h < n && fv[order[h]] != fv[order[h - 1]]) h0 = h;
    if (h0 < 0) return;
    for (int h = 0; h < n; ++h) wf[order[h]] = h < h0 ? 0 : 1;
    // f changes by 2 at most along an edge: the vertices next to the other
    // side lie in the band of f from f(order[h0]) - 2 to f(order[h0 - 1]) + 2
    int b0 = h0, b1 = h0;
    while (b0 > 0 && fv[order[b0 - 1]] >= fv[order[h0]] - 2) --b0;
    while (b1 < n && fv[order[b1]] <= fv[order[h0 - 1]] + 2) ++b1;
    int next[2] = {0, 0};  // vertices of each side next to the other
    for (int h = b0; h < b1; ++h) {
      const int v = order[h];
      for (int k = xadj[v]; k < xadj[v + 1]; ++k)
        if (wf[adj[k]] != wf[v]) {
          ++next[wf[v]];
          break;
        }
    }
    const int sep = next[1] <= next[0] ? 1 : 0;
    if (next[sep] >= ns) return;  // no smaller separator (before settling)
    sv.clear();
    for (int h = b0; h < b1; ++h) {
      const int v = order[h];
      if (wf[v] != sep) continue;
      for (int k = xadj[v]; k < xadj[v + 1]; ++k)
        if (wf[adj[k]] == 1 - sep) {
          sv.push_back(v);
          break;
        }
    }
    for (int v : sv) wf[v] = 2;
    std::sort(sv.begin(), sv.end());  // settled in index order, as the level's
    int nsf = 0;
    for (int v : sv) nsf += settle(wf.data(), v);
    int cnt[3] = {0, 0, 0};
    for (int v = 0; v < n; ++v) ++cnt[wf[v]];
    if (nsf < ns && std::min(cnt[0], cnt[1]) >= 0.47 * n) {
      std::copy(wf.begin(), wf.end(), where);
      ns = nsf;
    }
  };
  d.lev.assign(n, -1), d.q.resize(n);
  search(o, least_degree(a, a.lev[a.q[n / 2]]));
  search(d, least_degree(o, o.levels() - 1));
  candidate(a, o);
  candidate(a, d);
  candidate(o, d);  // also when D is A: (B, A) splits ties of (A, B) otherwise
  return ns;
}

// Debian 12's libopenblas0-serial 0.3.21 is built without USE_LOCKING: its
// blas_memory_alloc claims a buffer of the shared table (memory[].used)
// with no lock or atomic (objdump: the only locks are around the one-time
// initialisation), and every level-3 call takes such a buffer, so two threads
// may compute in the same buffer.  The pthreads build (SMP) locks that table;
// set to one thread it runs each call on its caller.  OpenBLAS's OpenMP build
// is not assumed safe for calls from threads outside OpenMP.  Other BLAS
// (reference, BLIS, MKL) keep no such shared buffers.
const BlasInfo& blas_info() {
  static const BlasInfo info = [] {
    BlasInfo b;
    auto config = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
    auto parallel = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
    auto set_threads = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (config && parallel) {
      b.name = config();
      const int p = parallel();  // 0 sequential, 1 pthreads, 2 OpenMP
      if (set_threads) set_threads(1);
      b.concurrent = p == 1 || (p == 0 && b.name.find("USE_LOCKING") != std::string::npos);
    } else {
      b.name = "unknown BLAS";
      b.concurrent = true;
    }
    g_dense.potrf = reinterpret_cast<potrf_fn>(dlsym(RTLD_DEFAULT, "dpotrf_"));
    g_dense.potrs = reinterpret_cast<potrs_fn>(dlsym(RTLD_DEFAULT, "dpotrs_"));
    g_dense.lauum = reinterpret_cast<lauum_fn>(dlsym(RTLD_DEFAULT, "dlauum_"));
    g_dense.trmv = reinterpret_cast<trmv_fn>(dlsym(RTLD_DEFAULT, "dtrmv_"));
    b.dense = g_dense.potrf && g_dense.potrs && g_dense.lauum && g_dense.trmv;
    return b;
  }();
  return info;
}

// One subdomain: M = [A_ii B_i; B_i' C] in local numbering (interior dofs
// ascending, then the separator in sep_ order), its upper triangle in CSC;
// after analyze() permuted by perm (position k holds local dof perm[k]),
// its lower triangle.
struct SplitCholesky::Part {
  int na = 0, m = 0, ns = 0;
  std::vector<int> glob;  // local -> global dof
  std::vector<int> p, i, src;  // M's pattern; value k from Ax[src[k]]
  std::vector<double> x;
  std::vector<int> perm;  // CAMD with the separator last, in sep_ order
  cholmod_common cc;
  cholmod_sparse A{};
  cholmod_factor* L = nullptr;
  std::vector<double> lss, P;  // Lss (lower, column-major ns x ns), Lss Lss'
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;  // cholmod_solve2 work
  std::vector<double> y, g;
  int status = 0;  // of the last factor: as SplitCholesky::factor
  std::string why;

  Part() { start_cholmod(cc); }
  ~Part() {
    free_factor();
    cholmod_finish(&cc);
  }
  void free_factor() {
    if (L) cholmod_free_factor(&L, &cc);
    if (X) cholmod_free_dense(&X, &cc);
    if (Y) cholmod_free_dense(&Y, &cc);
    if (E) cholmod_free_dense(&E, &cc);
    L = nullptr;
    X = Y = E = nullptr;
  }

  // CAMD ordering (separator last) and CHOLMOD's supernodal analysis with it
  bool analyze(bool serial) {
    A = csc_view(m, p.data(), i.data(), x.data());
    OmpSerialScope scope(serial);
    // CAMD with constraint sets: the interior's halves (level_bisect of
    // A_ii, M's first na columns, which hold rows < na only), then its
    // sub-separator, then the separator.  10 % fewer flops than CAMD with
    // the separator alone (2.2e8 vs 2.45e8 a subdomain of a 40k-equation 2D
    // grid, with METIS's bisection); a full nested dissection of A_ii 2.0e8,
    // but its analysis 3x longer.
    std::vector<int> cmember(m, 2);
    {
      std::vector<int> w(na, 0);
      if (na >= 1000) level_bisect(na, p.data(), i.data(), w.data());
      for (int k = 0; k < na; ++k) cmember[k] = w[k] == 2 ? 1 : 0;
    }
    perm.assign(m, 0);
    if (!cholmod_camd(&A, nullptr, 0, cmember.data(), perm.data(), &cc)) {
      why = "CAMD failed (status " + std::to_string(cc.status) + ")";
      return false;
    }
    for (int k = na; k < m; ++k)
      if (perm[k] < na) {
        why = "CAMD did not order the separator last";
        return false;
      }
    for (int k = na; k < m; ++k) perm[k] = k;  // the separator in sep_ order: both Lss alike
    // M itself permuted, its lower triangle: with the natural ordering
    // CHOLMOD's supernodal factorisation reads it as it is (an upper
    // triangle or a permutation costs a transpose in every factorisation)
    {
      std::vector<int> lp, li, lsrc;
      lower_permuted(m, p.data(), i.data(), perm, lp, li, lsrc);
      for (int& t : lsrc) t = src[t];  // to K's entries
      p.swap(lp), i.swap(li), src.swap(lsrc);
      A.p = p.data();
      A.i = i.data();
      A.stype = -1;
    }
    cc.nmethods = 1;
    cc.method[0].ordering = CHOLMOD_NATURAL;
    cc.postorder = 0;  // keeps the separator last
    L = cholmod_analyze(&A, &cc);
    if (!L || !L->is_super) {
      why = "CHOLMOD analysis of a subdomain failed (status " + std::to_string(cc.status) + ")";
      return false;
    }
    if (L->ordering != CHOLMOD_NATURAL) {
      why = "CHOLMOD changed the natural ordering";
      return false;
    }
    lss.assign((size_t)ns * ns, 0.0);
    P.assign((size_t)ns * ns, 0.0);
    y.assign(m, 0.0);
    g.assign(ns, 0.0);
    return true;
  }

  void factor(const double* Ax, bool serial) {
    for (size_t k = 0; k < src.size(); ++k) x[k] = Ax[src[k]];
    {
      OmpSerialScope scope(serial);
      cholmod_factorize(&A, L, &cc);
    }
    if (cc.status == CHOLMOD_NOT_POSDEF) {
      status = 1;
      why = "a subdomain matrix is not positive definite";
      return;
    }
    if (cc.status != CHOLMOD_OK) {
      status = -1;
      why = "CHOLMOD factorisation of a subdomain failed (status " + std::to_string(cc.status) + ")";
      return;
    }
    status = 0;
    if (ns == 0) return;
    // Lss: the columns >= na of the supernodal L (each supernode a dense
    // column-major block, its rows in L->s, own columns first)
    std::fill(lss.begin(), lss.end(), 0.0);
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    const int* px = static_cast<const int*>(L->px);
    const int* ls = static_cast<const int*>(L->s);
    const double* lx = static_cast<const double*>(L->x);
    for (size_t s = 0; s < L->nsuper; ++s) {
      const int k1 = super[s], k2 = super[s + 1];
      if (k2 <= na) continue;
      const int nsrow = pi[s + 1] - pi[s];
      for (int k = std::max(k1, na); k < k2; ++k) {
        const int c = k - k1;
        for (int r = c; r < nsrow; ++r)
          lss[(size_t)(ls[pi[s] + r] - na) + (size_t)(k - na) * ns] = lx[px[s] + r + (size_t)c * nsrow];
      }
    }
    // P = Lss Lss' (lower triangle).  With J the reversal, J Lss J (the
    // array reversed) is upper triangular and LAPACK's dlauum overwrites it
    // with (J Lss J)(J Lss J)' = J P J; reversed back, P.  ns^3 / 3 flops,
    // a third of dsyrk's on the full square.
    std::reverse_copy(lss.begin(), lss.end(), P.begin());
    int info = 0;
    g_dense.lauum("U", &ns, P.data(), &ns, &info, 1);
    std::reverse(P.begin(), P.end());
  }

  // y = L^-1 P [f_i; 0], g = Lss b_i with b_i the trailing part of y
  bool forward(const double* b, bool serial) {
    for (int k = 0; k < na; ++k) y[k] = b[glob[perm[k]]];
    std::fill(y.begin() + na, y.end(), 0.0);
    cholmod_dense B = dense_view(y.data(), m);
    {
      OmpSerialScope scope(serial);
      if (!cholmod_solve2(CHOLMOD_L, L, &B, nullptr, &X, nullptr, &Y, &E, &cc)) return false;
    }
    std::memcpy(y.data(), X->x, sizeof(double) * m);
    if (ns == 0) return true;
    std::copy(y.begin() + na, y.end(), g.begin());
    const int inc = 1;
    g_dense.trmv("L", "N", "N", &ns, lss.data(), &ns, g.data(), &inc, 1, 1, 1);
    return true;
  }

  // [x_i; x_s] = P' L'^-1 [a_i; Lss' x_s]: the interior part into x
  bool back(const double* xs, double* xout, bool serial) {
    if (ns > 0) {
      std::copy(xs, xs + ns, y.begin() + na);
      const int inc = 1;
      g_dense.trmv("L", "T", "N", &ns, lss.data(), &ns, y.data() + na, &inc, 1, 1, 1);
    }
    cholmod_dense B = dense_view(y.data(), m);
    {
      OmpSerialScope scope(serial);
      if (!cholmod_solve2(CHOLMOD_Lt, L, &B, nullptr, &X, nullptr, &Y, &E, &cc)) return false;
    }
    const double* w = static_cast<const double*>(X->x);
    for (int k = 0; k < na; ++k) xout[glob[perm[k]]] = w[k];
    return true;
  }
};

SplitCholesky::SplitCholesky() {}
SplitCholesky::~SplitCholesky() {}

void SplitCholesky::clear() {
  part_[0].reset();
  part_[1].reset();
  n_ = ns_ = 0;
}

int SplitCholesky::part_size(int i) const { return part_[i] ? part_[i]->na : 0; }
double SplitCholesky::lnz() const {
  return part_[0] && part_[1] ? part_[0]->cc.lnz + part_[1]->cc.lnz : 0.0;
}
double SplitCholesky::flops() const {
  return part_[0] && part_[1] ? part_[0]->cc.fl + part_[1]->cc.fl + (double)ns_ * ns_ * ns_ * (2.0 + 1.0 / 3) : 0.0;
}

bool SplitCholesky::analyze(int n, const int* Ap, const int* Ai, Team* team, bool serial, std::string& why) {
  clear();
  if (!blas_info().dense) {
    why = "no dense BLAS / LAPACK found";
    return false;
  }
  n_ = n;
  for (auto& q : part_) q = std::make_unique<Part>();
  // 0 / 1 left / right, 2 separator: whole connected components when they
  // make two balanced sides (an empty separator), else level_bisect
  std::vector<int> where(n);
  if (team && team->size() >= 2) {  // both at once (1.5-2 ms each on the 20k step)
    std::vector<int> bisected(n);
    bool comps = false;
    both(team, [&](int h) {
      if (h == 0)
        comps = split_components(n, Ap, Ai, where);
      else
        level_bisect(n, Ap, Ai, bisected.data());
    });
    if (!comps) where.swap(bisected);
  } else if (!split_components(n, Ap, Ai, where)) {
    level_bisect(n, Ap, Ai, where.data());
  }
  int count[3] = {0, 0, 0};
  std::vector<int> loc(n);  // index within the dof's part, or in the separator
  for (int g = 0; g < n; ++g) {
    if (where[g] < 0 || where[g] > 2) {
      why = "bisection out of range";
      return false;
    }
    loc[g] = count[where[g]]++;
  }
  ns_ = count[2];
  if (std::min(count[0], count[1]) < n / 8) {
    why = "unbalanced bisection (" + std::to_string(count[0]) + " / " + std::to_string(count[1]) + ")";
    return false;
  }
  if (ns_ > kMaxSeparator || ns_ > n / 4) {
    why = "separator too large (" + std::to_string(ns_) + ")";
    return false;
  }
  sep_.clear();
  for (int g = 0; g < n; ++g)
    if (where[g] == 2) sep_.push_back(g);
  for (int h = 0; h < 2; ++h) {
    Part& q = *part_[h];
    q.na = count[h];
    q.ns = ns_;
    q.m = q.na + ns_;
    q.glob.assign(q.m, 0);
    for (int g = 0; g < n; ++g)
      if (where[g] == h) q.glob[loc[g]] = g;
    for (int t = 0; t < ns_; ++t) q.glob[q.na + t] = sep_[t];
  }
  // entries (rows <= column) to the parts, each part's on its thread from
  // its own columns (an entry between the sides is in a column of one):
  // (row, column, source) with row <= column in local numbering; C's into
  // both and (thread 0) into S's list
  c_src_.clear(), c_pos_.clear();
  bool coupled[2] = {false, false}, ok[2] = {false, false};
  both(team, [&](int h) {
    Part& q = *part_[h];
    std::vector<int> ent;
    ent.reserve(3 * (size_t)Ap[n] * (q.m + 1) / n);
    for (int j = 0; j < q.m; ++j) {
      const int c = q.glob[j], wc = where[c];
      for (int k = Ap[c]; k < Ap[c + 1]; ++k) {
        const int r = Ai[k];
        if (r > c) continue;  // CHOLMOD reads the upper triangle only
        const int wr = where[r];
        if (wr + wc == 1) {
          coupled[h] = true;
          continue;
        }
        if (h == 0 && wr == 2 && wc == 2) {
          const int a = std::max(loc[r], loc[c]), b = std::min(loc[r], loc[c]);
          c_src_.push_back(k);
          c_pos_.push_back(a + b * ns_);
        }
        if ((wr != h && wr != 2) || (wc != h && wc != 2)) continue;
        int lr = wr == 2 ? q.na + loc[r] : loc[r], lc = wc == 2 ? q.na + loc[c] : loc[c];
        if (lr > lc) std::swap(lr, lc);
        ent.push_back(lr), ent.push_back(lc), ent.push_back(k);  // (insert of a braced list: 3x slower)
      }
    }
    if (coupled[h]) return;
    sorted_csc(q.m, ent, q.p, q.i, q.src);
    q.x.assign(q.src.size(), 0.0);
    ok[h] = q.analyze(serial);
  });
  if (coupled[0] || coupled[1]) {
    why = "the two sides are coupled: not a separator";
    return false;
  }
  for (int h = 0; h < 2; ++h)
    if (!ok[h]) {
      why = part_[h]->why;
      return false;
    }
  S_.assign((size_t)ns_ * ns_, 0.0);
  rs_.assign(ns_, 0.0);
  return true;
}

int SplitCholesky::factor(const double* Ax, Team* team, bool serial, std::string& why) {
  both(team, [&](int h) { part_[h]->factor(Ax, serial); });
  for (int h = 0; h < 2; ++h)
    if (part_[h]->status != 0) {
      why = part_[h]->why;
      return part_[h]->status;
    }
  if (ns_ == 0) return 0;
  // S = Lss_1 Lss_1' + Lss_2 Lss_2' - C (lower triangle), then S = L_S L_S'
  const std::vector<double>&P0 = part_[0]->P, &P1 = part_[1]->P;
  for (int j = 0; j < ns_; ++j)
    for (int i = j; i < ns_; ++i) {
      const size_t k = i + (size_t)j * ns_;
      S_[k] = P0[k] + P1[k];
    }
  for (size_t t = 0; t < c_src_.size(); ++t) S_[c_pos_[t]] -= Ax[c_src_[t]];
  int info = 0;
  g_dense.potrf("L", &ns_, S_.data(), &ns_, &info, 1);
  if (info != 0) {
    why = info > 0 ? "the separator's Schur complement is not positive definite"
                   : "dpotrf failed (info " + std::to_string(info) + ")";
    return info > 0 ? 1 : -1;
  }
  return 0;
}

bool SplitCholesky::solve(const double* b, double* x, Team* team, bool serial, std::string& why) {
  bool ok[2] = {false, false};
  both(team, [&](int h) { ok[h] = part_[h]->forward(b, serial); });
  if (!ok[0] || !ok[1]) {
    why = "CHOLMOD solve of a subdomain failed";
    return false;
  }
  if (ns_ > 0) {
    // S x_s = f_s - B1' A11^-1 f_1 - B2' A22^-1 f_2 = f_s + Lss_1 b_1 + Lss_2 b_2
    const std::vector<double>&g0 = part_[0]->g, &g1 = part_[1]->g;
    for (int t = 0; t < ns_; ++t) rs_[t] = b[sep_[t]] + g0[t] + g1[t];
    const int one = 1;
    int info = 0;
    g_dense.potrs("L", &ns_, &one, S_.data(), &ns_, rs_.data(), &ns_, &info, 1);
    for (int t = 0; t < ns_; ++t) x[sep_[t]] = rs_[t];
  }
  both(team, [&](int h) { ok[h] = part_[h]->back(rs_.data(), x, serial); });
  if (!ok[0] || !ok[1]) {
    why = "CHOLMOD solve of a subdomain failed";
    return false;
  }
  return true;
}

}  // namespace detail
}  // namespace fehost
