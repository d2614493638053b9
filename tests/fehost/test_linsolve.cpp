// fehost::LinearSolver on matrices large enough for SuiteSparse's big blocks
// (>= 1 MiB: kept and reused across patterns) and for CHOLMOD's OpenMP
// regions: solutions checked by their residual, one solver through several
// patterns, CHOLMOD and UMFPACK, serial regions as plain calls.
#include <gtest/gtest.h>

#include <SuiteSparse_config.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "fehost/linsolve.hpp"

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
