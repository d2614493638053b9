// fehost::LinearSolver on matrices large enough for SuiteSparse's big blocks
// (>= 1 MiB: kept and reused across patterns) and for CHOLMOD's OpenMP
// regions: solutions checked by their residual, one solver through several
// patterns, CHOLMOD and UMFPACK, serial regions as plain calls.
#include <gtest/gtest.h>

#include <SuiteSparse_config.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "fehost/linsolve.hpp"
#include "fehost/linsolve_split.hpp"

namespace {

// Full CSC (rows sorted) of s * (5-point Laplacian + shift) on an m x m grid:
// SPD for s = 1, negative definite for s = -1.
struct Csc {
  int n = 0;
  std::vector<int> p, i;
  std::vector<double> x;
};
Csc grid(int m, double s, double shift) {
  Csc A;
  A.n = m * m;
  A.p.push_back(0);
  for (int c = 0; c < A.n; ++c) {
    const int r = c / m, q = c % m;
    auto add = [&](int row, double v) { A.i.push_back(row), A.x.push_back(s * v); };
    if (r > 0) add(c - m, -1);
    if (q > 0) add(c - 1, -1);
    add(c, 4 + shift);
    if (q < m - 1) add(c + 1, -1);
    if (r < m - 1) add(c + m, -1);
    A.p.push_back((int)A.i.size());
  }
  return A;
}

// The rows <= column of A (what CHOLMOD reads).
Csc upper(const Csc& A) {
  Csc U;
  U.n = A.n;
  U.p.push_back(0);
  for (int c = 0; c < A.n; ++c) {
    for (int k = A.p[c]; k < A.p[c + 1]; ++k)
      if (A.i[k] <= c) U.i.push_back(A.i[k]), U.x.push_back(A.x[k]);
    U.p.push_back((int)U.i.size());
  }
  return U;
}

double residual(const Csc& A, const std::vector<double>& x, const std::vector<double>& b) {
  std::vector<double> r(b);
  for (int c = 0; c < A.n; ++c)
    for (int k = A.p[c]; k < A.p[c + 1]; ++k) r[A.i[k]] -= A.x[k] * x[c];
  double rr = 0, bb = 0;
  for (int k = 0; k < A.n; ++k) rr += r[k] * r[k], bb += b[k] * b[k];
  return std::sqrt(rr / bb);
}

std::vector<double> rhs(int n) {
  std::vector<double> b(n);
  for (int k = 0; k < n; ++k) b[k] = std::sin(0.37 * k) + 0.1;
  return b;
}

}  // namespace

// One solver, three patterns in turn (150^2: the factor's values ~ 8 MB),
// each factorised twice: the reused blocks give the same, correct solution.
TEST(FehostLinsolve, BigBlocksReusedAcrossPatterns) {
  fehost::LinearSolver s;
  s.set_serial_cholmod(true);
  const long regions0 = fehost::LinearSolver::plain_regions();
  std::vector<double> first;
  for (int m : {150, 120, 150}) {
    const Csc A = grid(m, 1.0, 0.01);
    const std::vector<double> b = rhs(A.n);
    s.set_pattern(A.n, A.p.data(), A.i.data());
    for (int rep = 0; rep < 2; ++rep) {
      ASSERT_TRUE(s.factor(A.x.data(), true)) << s.why();
      std::vector<double> x(A.n);
      ASSERT_TRUE(s.solve(b.data(), x.data())) << s.why();
      EXPECT_LT(residual(A, x, b), 1e-12) << "m = " << m << ", factorisation " << rep;
      if (m != 150) continue;
      if (first.empty()) {
        first = x;
      } else {
        EXPECT_EQ(x, first) << "the same matrix, a reused block: bit-identical";
      }
    }
  }
  EXPECT_EQ(s.used(), "cholmod");
  // the allocator stays installed (CHOLMOD's start of a new solver must not reset it)
  fehost::LinearSolver other;
  EXPECT_NE(reinterpret_cast<void*>(SuiteSparse_config.malloc_func), reinterpret_cast<void*>(&std::malloc));
  EXPECT_NE(reinterpret_cast<void*>(SuiteSparse_config.free_func), reinterpret_cast<void*>(&std::free));
  // CHOLMOD's supernodal factorisation opens OpenMP regions; serial, they ran
  // as plain calls through fehost's GOMP_parallel, not libgomp's
  EXPECT_GT(fehost::LinearSolver::plain_regions(), regions0);
}

// Negative definite: CHOLMOD refuses, UMFPACK (its numeric workspace is a big
// block, calloc'ed and realloc'ed) solves, on two patterns in turn.
TEST(FehostLinsolve, UmfpackOnBigBlocks) {
  fehost::LinearSolver s;
  for (int m : {110, 90, 110}) {
    const Csc A = grid(m, -1.0, 0.01);
    const std::vector<double> b = rhs(A.n);
    s.set_pattern(A.n, A.p.data(), A.i.data());
    ASSERT_TRUE(s.factor(A.x.data(), true)) << s.why();
    std::vector<double> x(A.n);
    ASSERT_TRUE(s.solve(b.data(), x.data())) << s.why();
    EXPECT_LT(residual(A, x, b), 1e-12) << "m = " << m;
  }
  EXPECT_EQ(s.used(), "umfpack");
}

// Serial regions as plain calls and CHOLMOD's own team: the same factor
// (its regions only clear, copy and scatter), bit for bit.
TEST(FehostLinsolve, PlainRegionsAndTeamAgree) {
  const Csc A = grid(140, 1.0, 0.01);
  const std::vector<double> b = rhs(A.n);
  std::vector<double> x[2];
  for (int serial : {0, 1}) {
    fehost::LinearSolver s;
    s.set_serial_cholmod(serial);
    s.set_pattern(A.n, A.p.data(), A.i.data());
    ASSERT_TRUE(s.factor(A.x.data(), true)) << s.why();
    x[serial].resize(A.n);
    ASSERT_TRUE(s.solve(b.data(), x[serial].data())) << s.why();
  }
  EXPECT_EQ(x[0], x[1]);
  EXPECT_LT(residual(A, x[1], b), 1e-12);
}

// An upper-triangle pattern: CHOLMOD reads it as it is; UMFPACK (negative
// definite) gets both triangles mirrored from it.  The same solutions as on the
// full pattern.
TEST(FehostLinsolve, UpperTrianglePatternForBothSolvers) {
  for (double sign : {1.0, -1.0}) {
    const Csc A = grid(60, sign, 0.01);
    const Csc U = upper(A);
    ASSERT_LT(U.i.size(), A.i.size());
    const std::vector<double> b = rhs(A.n);
    std::vector<double> xf(A.n), xu(A.n);
    fehost::LinearSolver full, up;
    full.set_pattern(A.n, A.p.data(), A.i.data());
    up.set_pattern(U.n, U.p.data(), U.i.data(), true);
    for (int rep = 0; rep < 2; ++rep) {  // the mirrored values are refreshed by each factor()
      ASSERT_TRUE(full.factor(A.x.data(), true)) << full.why();
      ASSERT_TRUE(up.factor(U.x.data(), true)) << up.why();
      ASSERT_TRUE(full.solve(b.data(), xf.data()));
      ASSERT_TRUE(up.solve(b.data(), xu.data()));
      EXPECT_EQ(up.used(), full.used());
      EXPECT_EQ(up.used(), sign > 0 ? "cholmod" : "umfpack");
      EXPECT_LT(residual(A, xu, b), 1e-12);
      for (int k = 0; k < A.n; ++k) EXPECT_NEAR(xu[k], xf[k], 1e-12 * std::fabs(xf[k]) + 1e-300);
    }
    // an unsymmetric matrix has no upper-only form: refused with a reason
    EXPECT_FALSE(up.factor(U.x.data(), false));
    EXPECT_FALSE(up.why().empty());
  }
}

// ---------------------------------------------------------------- the split
namespace {

// Plane-strain linear triangles (E = 1, nu = 0.3) on an m x m node grid, two
// dofs a node, + shift * I: SPD for shift > 0, indefinite for shift well
// below 0.  Full CSC, rows sorted.  With gap, a second grid of m x m nodes
// beside it, not coupled to the first (two components).
// With checker, the cells' diagonals alternate in a checkerboard (as
// bench/fehost.cpp's blocks).
Csc elastic(int m, double shift, bool gap = false, bool checker = false) {
  const int nodes = m * m * (gap ? 2 : 1);
  const double nu = 0.3, f = 1.0 / ((1 + nu) * (1 - 2 * nu));
  const double D[3][3] = {{f * (1 - nu), f * nu, 0}, {f * nu, f * (1 - nu), 0}, {0, 0, f * (1 - 2 * nu) / 2}};
  struct T {
    int r, c;
    double v;
  };
  std::vector<T> t;
  for (int g = 0; g < (gap ? 2 : 1); ++g)
    for (int a = 0; a + 1 < m; ++a)
      for (int b = 0; b + 1 < m; ++b) {
        const int o = g * m * m, n00 = o + a * m + b, n01 = n00 + 1, n10 = n00 + m, n11 = n10 + 1;
        const bool flip = checker && (a + b) % 2;
        for (const auto& tri : flip ? std::vector<std::vector<int>>{{n00, n01, n10}, {n01, n11, n10}}
                                    : std::vector<std::vector<int>>{{n00, n01, n11}, {n00, n11, n10}}) {
          double x[3], y[3];
          for (int k = 0; k < 3; ++k) x[k] = (tri[k] - o) % m, y[k] = (tri[k] - o) / m * 1.1;
          const double area = 0.5 * std::fabs((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]));
          double B[3][6] = {};
          for (int k = 0; k < 3; ++k) {
            const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            const double bk = (y[k1] - y[k2]) / (2 * area), ck = (x[k2] - x[k1]) / (2 * area);
            B[0][2 * k] = bk, B[1][2 * k + 1] = ck, B[2][2 * k] = ck, B[2][2 * k + 1] = bk;
          }
          for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) {
              double v = 0;
              for (int p = 0; p < 3; ++p)
                for (int q = 0; q < 3; ++q) v += B[p][i] * D[p][q] * B[q][j];
              t.push_back({2 * tri[i / 2] + i % 2, 2 * tri[j / 2] + j % 2, v * area});
            }
        }
      }
  for (int k = 0; k < 2 * nodes; ++k) t.push_back({k, k, shift});
  std::sort(t.begin(), t.end(), [](const T& a, const T& b) { return a.c != b.c ? a.c < b.c : a.r < b.r; });
  Csc A;
  A.n = 2 * nodes;
  A.p.assign(A.n + 1, 0);
  for (size_t k = 0; k < t.size(); ++k) {
    if (k > 0 && t[k].r == t[k - 1].r && t[k].c == t[k - 1].c) {
      A.x.back() += t[k].v;
      continue;
    }
    A.i.push_back(t[k].r), A.x.push_back(t[k].v);
    ++A.p[t[k].c + 1];
  }
  for (int c = 0; c < A.n; ++c) A.p[c + 1] += A.p[c];
  return A;
}

// x of A x = b by a solver with the given split mode and threads
std::vector<double> solve_with(const Csc& A, const std::vector<double>& b, int split, int threads,
                               bool* split_used = nullptr, int* separator = nullptr) {
  fehost::LinearSolver s;
  s.set_threads(threads);
  s.set_split(split);
  s.set_pattern(A.n, A.p.data(), A.i.data());
  std::vector<double> x(A.n);
  EXPECT_TRUE(s.factor(A.x.data(), true)) << s.why();
  EXPECT_TRUE(s.solve(b.data(), x.data())) << s.why();
  if (split_used) *split_used = s.split_used();
  if (separator) *separator = s.split_separator();
  return x;
}

double rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double dd = 0, bb = 0;
  for (size_t k = 0; k < a.size(); ++k) dd += (a[k] - b[k]) * (a[k] - b[k]), bb += b[k] * b[k];
  return std::sqrt(dd / bb);
}

}  // namespace

// 2D elasticity, 24 200 equations: the split (forced, and automatic on one
// or two threads) agrees with the single factor to round-off; the automatic
// split's x is the same on one thread as on two.
TEST(FehostLinsolveSplit, AgreesWithSingleFactor) {
  const Csc A = elastic(110, 1e-3);
  ASSERT_GE(A.n, fehost::LinearSolver::kSplitMinN);
  const std::vector<double> b = rhs(A.n);
  bool used = false;
  int ns = 0;
  const std::vector<double> x1 = solve_with(A, b, 0, 1, &used);
  EXPECT_FALSE(used);
  const std::vector<double> xs = solve_with(A, b, 1, 2, &used, &ns);
  EXPECT_TRUE(used);
  EXPECT_GT(ns, 100);  // a line of ~110 nodes across the grid
  EXPECT_LT(ns, 600);
  EXPECT_LT(residual(A, xs, b), 1e-12);
  EXPECT_LT(rel_diff(xs, x1), 1e-12);
  const std::vector<double> xa = solve_with(A, b, -1, 2, &used);
  EXPECT_TRUE(used) << fehost::LinearSolver::blas_name();
  EXPECT_LT(rel_diff(xa, x1), 1e-12);
  const std::vector<double> xa1 = solve_with(A, b, -1, 1, &used);
  EXPECT_TRUE(used);
  EXPECT_EQ(xa1, xa);
}

// One thread running both subdomains in turn, or two at once: bit-identical.
TEST(FehostLinsolveSplit, ThreadCountIndependent) {
  const Csc A = elastic(100, 1e-3);
  const std::vector<double> b = rhs(A.n);
  bool u1 = false, u2 = false;
  const std::vector<double> x1 = solve_with(A, b, 1, 1, &u1);
  const std::vector<double> x2 = solve_with(A, b, 1, 2, &u2);
  EXPECT_TRUE(u1 && u2);
  EXPECT_EQ(x1, x2);
}

// Alternating diagonals (the separator straight across, from level_bisect's
// perpendicular candidates): the split agrees with the single factor, and
// one thread with two bit for bit.
TEST(FehostLinsolveSplit, CheckerGridAgrees) {
  const Csc A = elastic(100, 1e-3, false, true);
  const std::vector<double> b = rhs(A.n);
  bool u1 = false, u2 = false;
  int ns = 0;
  const std::vector<double> x2 = solve_with(A, b, 1, 2, &u2, &ns);
  const std::vector<double> x1 = solve_with(A, b, 1, 1, &u1);
  EXPECT_TRUE(u1 && u2);
  EXPECT_LE(ns, 2 * 100 + 4);
  EXPECT_EQ(x1, x2);
  EXPECT_LT(residual(A, x2, b), 1e-12);
  EXPECT_LT(rel_diff(x2, solve_with(A, b, 0, 1)), 1e-12);
}

// Two components of equal size: an empty separator, S of size 0.
TEST(FehostLinsolveSplit, DisconnectedSides) {
  const Csc A = elastic(60, 1e-3, true);
  const std::vector<double> b = rhs(A.n);
  bool used = false;
  int ns = -1;
  const std::vector<double> xs = solve_with(A, b, 1, 2, &used, &ns);
  EXPECT_TRUE(used);
  EXPECT_EQ(ns, 0);
  EXPECT_LT(residual(A, xs, b), 1e-12);
  EXPECT_LT(rel_diff(xs, solve_with(A, b, 0, 1)), 1e-12);
}

// Indefinite (K - 0.05 I): the split's subdomains or S are not positive
// definite; factor() falls back to CHOLMOD (refuses too), then UMFPACK.
TEST(FehostLinsolveSplit, IndefiniteFallsBack) {
  const Csc A = elastic(80, -0.05);
  const std::vector<double> b = rhs(A.n);
  fehost::LinearSolver s;
  s.set_threads(2);
  s.set_split(1);
  s.set_pattern(A.n, A.p.data(), A.i.data());
  ASSERT_TRUE(s.factor(A.x.data(), true)) << s.why();
  EXPECT_FALSE(s.split_used());
  EXPECT_FALSE(s.split_why().empty());
  EXPECT_EQ(s.used(), "umfpack");
  std::vector<double> x(A.n);
  ASSERT_TRUE(s.solve(b.data(), x.data())) << s.why();
  EXPECT_LT(residual(A, x, b), 1e-10);
}

// One pattern, new values at each factor(); then other patterns on the same
// solver: each solution agrees with a fresh single factor's.
TEST(FehostLinsolveSplit, NewValuesAndPatterns) {
  fehost::LinearSolver s;
  s.set_threads(2);
  s.set_split(1);
  for (int m : {90, 70, 90}) {
    Csc A = elastic(m, 1e-3, m == 70);
    const std::vector<double> b = rhs(A.n);
    s.set_pattern(A.n, A.p.data(), A.i.data());
    for (int rep = 0; rep < 3; ++rep) {
      for (int c = 0; c < A.n; ++c)  // a new diagonal, the same pattern
        for (int k = A.p[c]; k < A.p[c + 1]; ++k)
          if (A.i[k] == c) A.x[k] += 0.02 * rep * (1 + std::sin(0.1 * c));
      ASSERT_TRUE(s.factor(A.x.data(), true)) << s.why();
      EXPECT_TRUE(s.split_used()) << s.split_why();
      std::vector<double> x(A.n);
      ASSERT_TRUE(s.solve(b.data(), x.data())) << s.why();
      EXPECT_LT(residual(A, x, b), 1e-12) << "m = " << m << ", factorisation " << rep;
      EXPECT_LT(rel_diff(x, solve_with(A, b, 0, 1)), 1e-12);
    }
  }
  EXPECT_EQ(s.used(), "cholmod");
}

// Below kSplitMinN the automatic mode keeps the single factor.
TEST(FehostLinsolveSplit, SmallMatrixStaysSingle) {
  const Csc A = elastic(40, 1e-3);
  bool used = true;
  solve_with(A, rhs(A.n), -1, 2, &used);
  EXPECT_FALSE(used);
}

// The single factor (K permuted by its ordering, stored as the lower
// triangle, factorised without CHOLMOD's per-factorisation transpose) gives
// CHOLMOD's own x on the upper triangle bit for bit: both patterns, new
// values on one pattern, AMD as LinearSolver's single factor uses it.
TEST(FehostLinsolve, SingleFactorAsCholmodOwn) {
  Csc A = elastic(40, 1e-3, false, true);
  const std::vector<double> b = rhs(A.n);
  cholmod_common cc;
  fehost::detail::start_cholmod(cc);
  cc.nmethods = 1;
  cc.method[0].ordering = CHOLMOD_AMD;
  fehost::LinearSolver s, su;
  s.set_split(0), su.set_split(0);
  s.set_pattern(A.n, A.p.data(), A.i.data());
  Csc U = upper(A);
  su.set_pattern(U.n, U.p.data(), U.i.data(), true);
  for (int rep = 0; rep < 2; ++rep) {
    if (rep == 1) {
      for (int c = 0; c < A.n; ++c)  // new values, the same pattern
        for (int k = A.p[c]; k < A.p[c + 1]; ++k)
          if (A.i[k] == c) A.x[k] *= 1.1 + 0.1 * std::sin(0.3 * c);  // larger: still SPD
      const Csc U1 = upper(A);
      std::copy(U1.x.begin(), U1.x.end(), U.x.begin());
    }
    cholmod_sparse V = fehost::detail::csc_view(U.n, U.p.data(), U.i.data(), U.x.data());
    cholmod_factor* L = cholmod_analyze(&V, &cc);
    ASSERT_TRUE(L);
    ASSERT_TRUE(cholmod_factorize(&V, L, &cc));
    ASSERT_EQ(cc.status, CHOLMOD_OK);
    cholmod_dense B = fehost::detail::dense_view(const_cast<double*>(b.data()), A.n);
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, &B, &cc);
    ASSERT_TRUE(X);
    const double* xr = static_cast<const double*>(X->x);
    const std::vector<double> ref(xr, xr + A.n);
    cholmod_free_dense(&X, &cc);
    cholmod_free_factor(&L, &cc);
    std::vector<double> x(A.n), xu(A.n);
    ASSERT_TRUE(s.factor(A.x.data(), true)) << s.why();
    ASSERT_TRUE(s.solve(b.data(), x.data()));
    ASSERT_TRUE(su.factor(U.x.data(), true)) << su.why();
    ASSERT_TRUE(su.solve(b.data(), xu.data()));
    EXPECT_FALSE(s.split_used());
    EXPECT_EQ(s.used(), "cholmod");
    EXPECT_EQ(x, ref) << "factorisation " << rep;
    EXPECT_EQ(xu, ref) << "factorisation " << rep;
  }
  cholmod_finish(&cc);
}

// ---------------------------------------------------------------- level_bisect
namespace {

// A graph as a full CSC pattern (both triangles, rows sorted) from its edges.
Csc graph(int n, std::vector<std::pair<int, int>> edges) {
  for (size_t k = 0, m = edges.size(); k < m; ++k) edges.push_back({edges[k].second, edges[k].first});
  for (int v = 0; v < n; ++v) edges.push_back({v, v});
  std::sort(edges.begin(), edges.end(), [](auto a, auto b) { return a.second != b.second ? a.second < b.second : a.first < b.first; });
  Csc A;
  A.n = n;
  A.p.assign(n + 1, 0);
  for (const auto& e : edges) A.i.push_back(e.first), ++A.p[e.second + 1];
  for (int c = 0; c < n; ++c) A.p[c + 1] += A.p[c];
  A.x.assign(A.i.size(), 1.0);
  return A;
}

Csc path(int n) {
  std::vector<std::pair<int, int>> e;
  for (int v = 0; v + 1 < n; ++v) e.push_back({v, v + 1});
  return graph(n, e);
}

// where from level_bisect, checked: sides and separator in range, the
// returned size the separator's, no entry between the two sides, every
// separator vertex a neighbour of both sides; counts[0..2] the sizes
std::vector<int> bisect_checked(const Csc& A, int counts[3]) {
  std::vector<int> where(A.n, -1);
  const int ns = fehost::detail::level_bisect(A.n, A.p.data(), A.i.data(), where.data());
  counts[0] = counts[1] = counts[2] = 0;
  for (int w : where) {
    EXPECT_TRUE(w >= 0 && w <= 2);
    if (w >= 0 && w <= 2) ++counts[w];
  }
  EXPECT_EQ(ns, counts[2]);
  std::vector<int> sides(A.n, 0);  // bit s: a neighbour on side s
  for (int c = 0; c < A.n; ++c)
    for (int k = A.p[c]; k < A.p[c + 1]; ++k) {
      const int r = A.i[k];
      if (r == c) continue;
      EXPECT_FALSE(where[r] + where[c] == 1) << "edge " << r << " - " << c << " joins the two sides";
      if (where[r] < 2) sides[c] |= 1 << where[r];
      if (where[c] < 2) sides[r] |= 1 << where[c];
    }
  for (int v = 0; v < A.n; ++v)
    if (where[v] == 2) {
      EXPECT_EQ(sides[v], 3) << "separator vertex " << v << " not next to both sides";
    }
  return where;
}

}  // namespace

// 2D elasticity grid, 20 000 equations (2 dofs a node): a line of nodes
// across, halves within 3 % of n / 2; the same for the upper triangle alone
// (entries below the diagonal are ignored), and run after run.
TEST(FehostLinsolveSplit, LevelBisectGrid) {
  const int m = 100;
  const Csc A = elastic(m, 1e-3);
  int c[3];
  const std::vector<int> w = bisect_checked(A, c);
  EXPECT_GE(std::min(c[0], c[1]), 0.47 * A.n);
  EXPECT_GE(c[2], 2 * m / 2);  // crosses the grid
  EXPECT_LE(c[2], 2 * 2 * m);  // a line of nodes, not a band
  int cu[3];
  EXPECT_EQ(bisect_checked(upper(A), cu), w);
  EXPECT_EQ(bisect_checked(A, cu), w);
}

// A square grid (2D elasticity, 2 dofs a node) with alternating diagonals:
// the level from a corner runs along a diagonal (~1.4 m nodes); with the
// perpendicular candidates the separator is a line of m nodes straight
// across, balanced, and the same run after run.  With the diagonals all one
// way the level is already straight, and stays.
TEST(FehostLinsolveSplit, LevelBisectSquareStraight) {
  for (int m : {60, 100, 141}) {
    const Csc A = elastic(m, 1e-3, false, true);
    std::vector<int> level_only(A.n);
    const int ns_level = fehost::detail::level_bisect(A.n, A.p.data(), A.i.data(), level_only.data(), false);
    int c[3];
    const std::vector<int> w = bisect_checked(A, c);
    std::printf("m %d: separator %d (level alone %d), sides %d %d\n", m, c[2], ns_level, c[0], c[1]);
    EXPECT_LE(c[2], ns_level);
    EXPECT_LE(c[2], 2 * m + 4) << "m = " << m;  // one line of m nodes
    EXPECT_GE(std::min(c[0], c[1]), 0.47 * A.n);
    EXPECT_GT(ns_level, 2 * m + 4);  // the diagonal
    int c2[3];
    EXPECT_EQ(bisect_checked(A, c2), w);
    const Csc B = elastic(m, 1e-3);
    std::vector<int> wb(B.n);
    bisect_checked(B, c2);
    EXPECT_EQ(c2[2], fehost::detail::level_bisect(B.n, B.p.data(), B.i.data(), wb.data(), false));
  }
}

// A path: the middle vertex, the rest on either side; short paths and tiny
// graphs: a valid bisection, however degenerate.
TEST(FehostLinsolveSplit, LevelBisectPathAndTiny) {
  int c[3];
  const std::vector<int> w = bisect_checked(path(101), c);
  EXPECT_EQ(c[2], 1);
  EXPECT_EQ(c[0], 50);
  EXPECT_EQ(c[1], 50);
  EXPECT_EQ(w[50], 2);
  bisect_checked(path(3), c);
  EXPECT_EQ(c[2], 1);
  EXPECT_EQ(c[0] + c[1], 2);
  for (int n : {0, 1, 2}) {
    bisect_checked(path(n), c);
    EXPECT_EQ(c[2], 0) << n;
    EXPECT_EQ(c[0] + c[1], n);
  }
  bisect_checked(graph(4, {{0, 1}, {0, 2}, {0, 3}}), c);  // a star: no separator splits it evenly
  EXPECT_EQ(c[0] + c[1] + c[2], 4);
}

// Disconnected: two equal grids side by side (each bisected as a component
// of its own: the halves balanced, no separator needed), isolated vertices.
TEST(FehostLinsolveSplit, LevelBisectDisconnected) {
  const Csc A = elastic(40, 1e-3, true);
  int c[3];
  bisect_checked(A, c);
  EXPECT_GE(std::min(c[0], c[1]), 0.47 * A.n);
  EXPECT_LE(c[2], 2 * 40);
  bisect_checked(graph(10, {}), c);
  EXPECT_EQ(c[2], 0);
  EXPECT_EQ(c[0], 5);
  EXPECT_EQ(c[1], 5);
  // a path and, apart, a triangle: valid
  bisect_checked(graph(8, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {5, 6}, {6, 7}, {5, 7}}), c);
  EXPECT_EQ(c[0] + c[1] + c[2], 8);
}
