// tests/alpha_shape/test_alpha_shape.cpp — the production alpha shape against
// the paper's pairwise definition, closed-form tearing stretches, topology.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>

#include "alpha_shape/alpha_shape.hpp"
#include "tests/alpha_shape/pairwise_reference.hpp"

using alpha_shape::Point;
using alpha_shape::Result;
using Seg = std::array<int, 2>;

namespace {

// Equilateral lattice, rows along x, spacing h, nx by ny, optional jitter
// (uniform in [-jit, jit] * h per coordinate), optional stretch along x.
std::vector<Point> lattice(int nx, int ny, double h, double jit = 0, unsigned seed = 1,
                           double stretch_x = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> p;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double x = (i + 0.5 * (j % 2)) * h, y = j * h * std::sqrt(3.0) / 2;
      if (jit > 0) x += jit * h * u(rng), y += jit * h * u(rng);
      p.push_back({x * stretch_x, y});
    }
  return p;
}

std::vector<Point> random_cloud(int n, double w, double hgt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, w), uy(0, hgt);
  std::vector<Point> p(n);
  for (auto& q : p) q = {ux(rng), uy(rng)};
  return p;
}

std::vector<Seg> undirected(const std::vector<Seg>& s) {
  std::vector<Seg> u;
  for (const auto& e : s) u.push_back({std::min(e[0], e[1]), std::max(e[0], e[1])});
  std::sort(u.begin(), u.end());
  return u;
}

double loop_area(const std::vector<Point>& p, const std::vector<int>& loop) {
  double a = 0;
  for (size_t k = 0; k < loop.size(); ++k) {
    const Point &u = p[loop[k]], &v = p[loop[(k + 1) % loop.size()]];
    a += u.x * v.y - u.y * v.x;
  }
  return 0.5 * a;
}

double circumradius(const Point& a, const Point& b, const Point& c) {
  const double la = std::hypot(b.x - c.x, b.y - c.y), lb = std::hypot(a.x - c.x, a.y - c.y),
               lc = std::hypot(a.x - b.x, a.y - b.y);
  const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  return la * lb * lc / (2 * area2);
}

// Internal consistency of one Result, independent of how it was computed:
// triangles CCW with circumradius < r; a triangle edge used once (as a
// directed edge) is exactly a regular boundary segment with the body on the
// left; singular segments bound no triangle; loops use every regular segment
// once; isolated particles touch nothing.
void check_consistent(const std::vector<Point>& p, const Result& res, double r) {
  std::map<std::pair<int, int>, int> directed;
  std::vector<char> touched(p.size(), 0);
  for (const auto& t : res.triangles) {
    const Point &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    ASSERT_GT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0) << "triangle not CCW";
    ASSERT_LT(circumradius(a, b, c), r * (1 + 1e-12));
    for (int k = 0; k < 3; ++k) {
      ++directed[{t[k], t[(k + 1) % 3]}];
      touched[t[k]] = 1;
    }
  }
  std::set<std::pair<int, int>> once;
  for (const auto& [e, n] : directed) {
    ASSERT_EQ(n, 1) << "directed edge used twice";
    if (!directed.count({e.second, e.first})) once.insert(e);
  }
  std::set<Seg> singular(res.singular_edges.begin(), res.singular_edges.end());
  std::set<std::pair<int, int>> regular;
  for (const auto& s : res.boundary) {
    touched[s[0]] = touched[s[1]] = 1;
    if (singular.count(s)) {
      EXPECT_FALSE(directed.count({s[0], s[1]}) || directed.count({s[1], s[0]}));
      EXPECT_LT(s[0], s[1]);
    } else {
      regular.insert({s[0], s[1]});
    }
  }
  EXPECT_EQ(regular, once) << "regular boundary != triangle edges used once (body on the left)";
  EXPECT_EQ(singular.size(), res.singular_edges.size());
  std::set<std::pair<int, int>> in_loops;
  for (const auto& loop : res.loops)
    for (size_t k = 0; k < loop.size(); ++k)
      EXPECT_TRUE(in_loops.insert({loop[k], loop[(k + 1) % loop.size()]}).second);
  EXPECT_EQ(in_loops, regular);
  for (int i : res.isolated) EXPECT_FALSE(touched[i]) << "isolated particle " << i << " is used";
  std::set<int> dropped;
  for (const auto& d : res.duplicates) dropped.insert(d[0]);
  size_t n_touched = 0;
  for (size_t i = 0; i < p.size(); ++i) n_touched += touched[i];
  EXPECT_EQ(n_touched + res.isolated.size() + dropped.size(), p.size());
}

void expect_matches_definition(const std::vector<Point>& p, double alpha, double H) {
  const double r = alpha * H;
  const Result res = alpha_shape::compute(p, alpha, H);
  check_consistent(p, res, r);
  const auto ref = pairwise_reference::boundary(p, r);
  ASSERT_GT(ref.margin, 1e-9) << "configuration too close to a tie to judge in floating point";
  EXPECT_EQ(undirected(res.boundary), ref.segments) << "N=" << p.size() << " alpha=" << alpha;
}

}  // namespace

TEST(AlphaShapeDefinition, RandomCloudsMatchPairwiseDefinition) {
  // Random clouds have a tiny smallest distance, so H is set to the mean
  // spacing here; r spans the range from shredded to convex-hull-like.
  for (int n : {300, 1000, 2000}) {
    const double w = 3.0, h = 2.0, s = std::sqrt(w * h / n);
    const auto p = random_cloud(n, w, h, 7u + n);
    for (double a : {0.45, 0.8, 1.3, 2.2}) {
      SCOPED_TRACE(testing::Message() << "n=" << n << " alpha=" << a);
      expect_matches_definition(p, a, s);
    }
  }
}

TEST(AlphaShapeDefinition, JitteredLatticesMatchPairwiseDefinition) {
  // Equilateral and square lattices, jittered by 1e-3 h to avoid exact ties
  // (cocircular squares), with the paper's alpha values and beyond.
  const double h = 0.1;
  auto eq = lattice(50, 40, h, 1e-3, 3);  // 2000 particles
  std::vector<Point> sq;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 50; ++i) sq.push_back({(i + u(rng)) * h, (j + u(rng)) * h});
  for (const auto* p : {&eq, &sq}) {
    const double H = alpha_shape::smallest_distance(*p);
    for (double a : {0.6, 0.7, 0.8, 0.9, 1.5}) {
      SCOPED_TRACE(testing::Message() << (p == &eq ? "equilateral" : "square") << " alpha=" << a);
      expect_matches_definition(*p, a, H);
    }
  }
}

TEST(AlphaShapeDefinition, UndeformedLatticeIsOneBodyForPaperAlphas) {
  // Equilateral lattice: circumradius H/sqrt(3) = 0.577 H < r for alpha in
  // 0.7..0.9, so every lattice triangle is interior and the boundary is the
  // rectangle's rim: one CCW loop of 2(nx-1) + 2(ny-1) segments.
  const int nx = 30, ny = 20;
  const auto p = lattice(nx, ny, 1.0);
  const double H = alpha_shape::smallest_distance(p);
  EXPECT_NEAR(H, 1.0, 1e-12);
  for (double a : {0.7, 0.8, 0.9}) {
    const Result res = alpha_shape::compute(p, a, H);
    check_consistent(p, res, a * H);
    EXPECT_EQ(res.triangles.size(), size_t(2 * (nx - 1) * (ny - 1)));
    ASSERT_EQ(res.loops.size(), 1u);
    EXPECT_GT(loop_area(p, res.loops[0]), 0);
    EXPECT_EQ(res.boundary.size(), size_t(2 * (nx - 1) + 2 * (ny - 1)));
    EXPECT_TRUE(res.singular_edges.empty());
    EXPECT_TRUE(res.isolated.empty());
  }
  // On a square lattice (circumradius H/sqrt(2)) alpha = 0.7 already shreds it.
  std::vector<Point> sq;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) sq.push_back({double(i), double(j)});
  EXPECT_TRUE(alpha_shape::compute(sq, 0.7, 1.0).triangles.empty());
  EXPECT_EQ(alpha_shape::compute(sq, 0.72, 1.0).triangles.size(), 2u * 9 * 9);
}

TEST(AlphaShapeTearing, StretchedEquilateralLatticeTearsAtClosedForm) {
  // Stretch an equilateral lattice of spacing H along its rows (x) by lambda.
  // Every lattice triangle becomes isosceles with base b = lambda H (along x)
  // and height h = sqrt(3) H / 2; its circumcentre lies on the axis, at y0
  // above the base with y0^2 + b^2/4 = (h - y0)^2, so
  //   R(lambda) = (h^2 + b^2/4) / (2h) = H (3 + lambda^2) / (4 sqrt(3)).
  // While lambda < sqrt(3) the apex angle is < 90 deg, the lattice triangles
  // stay Delaunay, and they are interior while R < r = alpha H:
  //   lambda_f = sqrt(4 sqrt(3) alpha - 3)   (1.3602 / 1.5949 for alpha 0.7 / 0.8).
  // For alpha > sqrt(3)/2 that lambda_f exceeds sqrt(3): the rows' segments
  // flip to segments joining rows j and j+2 (length sqrt(3) H); the new
  // triangles (base sqrt(3) H, height lambda H / 2) have
  //   R'(lambda) = H (3 + lambda^2) / (4 lambda) < alpha H
  //   <=> lambda < lambda_t = 2 alpha + sqrt(4 alpha^2 - 3)  (2.2899 for alpha 0.9).
  // Checked 1e-6 below and above each critical value.
  const int nx = 20, ny = 12;
  const double H = 1.0;
  const size_t all_faces = 2 * (nx - 1) * (ny - 1);
  for (double a : {0.7, 0.8}) {
    const double lf = std::sqrt(4 * std::sqrt(3.0) * a - 3);
    ASSERT_LT(lf, std::sqrt(3.0));
    const auto below = lattice(nx, ny, H, 0, 1, lf * (1 - 1e-6));
    const auto above = lattice(nx, ny, H, 0, 1, lf * (1 + 1e-6));
    const Result rb = alpha_shape::compute(below, a, H), ra = alpha_shape::compute(above, a, H);
    check_consistent(below, rb, a * H);
    check_consistent(above, ra, a * H);
    EXPECT_EQ(rb.triangles.size(), all_faces) << "alpha " << a;
    EXPECT_EQ(rb.loops.size(), 1u);
    EXPECT_EQ(ra.triangles.size(), 0u) << "alpha " << a;
    EXPECT_TRUE(ra.loops.empty());
  }
  {
    const double a = 0.9, lt = 2 * a + std::sqrt(4 * a * a - 3);
    const auto below = lattice(nx, ny, H, 0, 1, lt * (1 - 1e-6));
    const auto above = lattice(nx, ny, H, 0, 1, lt * (1 + 1e-6));
    const Result rb = alpha_shape::compute(below, a, H), ra = alpha_shape::compute(above, a, H);
    check_consistent(below, rb, a * H);
    check_consistent(above, ra, a * H);
    // Rows j, j+1, j+2 give nx-1 such triangles per row pair on each side of
    // every row-(j+1) particle that has neighbours in both rows: at least (ny-2)(nx-2).
    EXPECT_GE(rb.triangles.size(), size_t((ny - 2) * (nx - 2)));
    EXPECT_EQ(ra.triangles.size(), 0u);
  }
  // The rows' own segments (length lambda H) are Gabriel while lambda < sqrt(3)
  // (apex outside their diametral circle), so once the faces have gone they
  // stay (singular) boundary exactly while lambda H <= 2 r: the paper's
  // lambda_c = 2 alpha (eq. 8).  alpha = 0.8: lambda_f = 1.5949 < 1.6 < sqrt(3).
  const double a = 0.8;
  auto row_segments = [&](const std::vector<Point>& p, const Result& res) {
    size_t n = 0;
    for (const auto& s : res.singular_edges)
      if (std::abs(p[s[0]].y - p[s[1]].y) < 1e-9) ++n;
    return n;
  };
  const auto below = lattice(nx, ny, H, 0, 1, 2 * a * (1 - 1e-6));
  const auto above = lattice(nx, ny, H, 0, 1, 2 * a * (1 + 1e-6));
  const Result rb = alpha_shape::compute(below, a, H), ra = alpha_shape::compute(above, a, H);
  EXPECT_EQ(rb.triangles.size(), 0u);
  EXPECT_EQ(row_segments(below, rb), size_t(ny * (nx - 1)));
  EXPECT_EQ(row_segments(above, ra), 0u);
  // A single chain of particles spaced H: segments exist iff lambda <= 2 alpha.
  for (double lam : {2 * a * (1 - 1e-9), 2 * a * (1 + 1e-9)}) {
    std::vector<Point> chain;
    for (int i = 0; i < 10; ++i) chain.push_back({i * lam * H, 0.0});
    const Result res = alpha_shape::compute(chain, a, H);
    EXPECT_EQ(res.singular_edges.size(), lam < 2 * a ? 9u : 0u);
    EXPECT_EQ(res.isolated.size(), lam < 2 * a ? 0u : 10u);
  }
}

TEST(AlphaShapeTopology, HoleGivesOuterCcwAndInnerCwLoop) {
  const double h = 1.0;
  std::vector<Point> p;
  for (const auto& q : lattice(40, 40, h, 2e-3, 11)) {
    const double dx = q.x - 20, dy = q.y - 17;
    if (dx * dx + dy * dy > 6.0 * 6.0) p.push_back(q);
  }
  const double H = alpha_shape::smallest_distance(p);
  const Result res = alpha_shape::compute(p, 0.8, H);
  check_consistent(p, res, 0.8 * H);
  ASSERT_EQ(res.loops.size(), 2u);
  std::vector<double> areas = {loop_area(p, res.loops[0]), loop_area(p, res.loops[1])};
  std::sort(areas.begin(), areas.end());
  EXPECT_LT(areas[0], 0);  // hole, CW
  // The hole is the union of the lattice triangles with a corner inside the
  // removed disc (radius 6): it contains the disc and lies within radius 6 + H.
  EXPECT_GT(-areas[0], M_PI * 36);
  EXPECT_LT(-areas[0], M_PI * 49);
  EXPECT_GT(areas[1], 0);  // outer, CCW
  EXPECT_NEAR(areas[1], 39.5 * 39 * std::sqrt(3.0) / 2, 0.05 * areas[1]);
  expect_matches_definition(p, 0.8, H);
}

TEST(AlphaShapeTopology, TwoSeparateBodies) {
  auto p = lattice(15, 10, 1.0, 1e-3, 21);
  const size_t n1 = p.size();
  for (const auto& q : lattice(12, 8, 1.0, 1e-3, 22)) p.push_back({q.x + 14.5 + 3.0, q.y + 2.0});
  const double H = alpha_shape::smallest_distance(p);
  const Result res = alpha_shape::compute(p, 0.9, H);
  check_consistent(p, res, 0.9 * H);
  ASSERT_EQ(res.loops.size(), 2u);
  for (const auto& loop : res.loops) {
    EXPECT_GT(loop_area(p, loop), 0);
    const bool first = (size_t)loop[0] < n1;
    for (int i : loop) EXPECT_EQ((size_t)i < n1, first) << "a loop spans both bodies";
  }
  for (const auto& t : res.triangles)
    EXPECT_TRUE(((size_t)t[0] < n1) == ((size_t)t[1] < n1) && ((size_t)t[1] < n1) == ((size_t)t[2] < n1));
  EXPECT_TRUE(res.singular_edges.empty());
  EXPECT_TRUE(res.isolated.empty());
  expect_matches_definition(p, 0.9, H);
}

// The output is a function of the particles, not of where the heap put CGAL's
// faces (it reports an edge from the face at the lower address): segments in
// (smaller, larger index) order, and the same after the heap was reshuffled.
TEST(AlphaShapeTopology, OutputOrderDependsOnParticlesAlone) {
  auto p = lattice(50, 30, 1.0, 0.05, 5);
  for (int k = 0; k < 6; ++k) p.push_back({60.0 + k, 0});  // a chain: singular edges
  p.push_back({60, 60});                                                         // and an isolated particle
  const double H = alpha_shape::smallest_distance(p);
  const Result a = alpha_shape::compute(p, 1.1, H);
  std::vector<std::vector<double>> hold;  // reshuffle the heap: CGAL's next blocks land elsewhere
  for (int k = 0; k < 200; ++k) hold.emplace_back(1 + (k * 7919) % 5000);
  for (size_t k = 0; k < hold.size(); k += 2) hold[k] = {};
  const Result b = alpha_shape::compute(p, 1.1, H);
  const auto key = [](const std::array<int, 2>& s) {
    return std::array<int, 3>{std::min(s[0], s[1]), std::max(s[0], s[1]), s[0]};
  };
  ASSERT_GT(a.boundary.size(), 100u);
  ASSERT_FALSE(a.singular_edges.empty());
  for (size_t k = 1; k < a.boundary.size(); ++k) ASSERT_LT(key(a.boundary[k - 1]), key(a.boundary[k]));
  EXPECT_TRUE(std::is_sorted(a.singular_edges.begin(), a.singular_edges.end()));
  EXPECT_EQ(a.boundary, b.boundary);
  EXPECT_EQ(a.singular_edges, b.singular_edges);
  EXPECT_EQ(a.loops, b.loops);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.isolated, b.isolated);
}

TEST(AlphaShapeTopology, SingularEdgeAndIsolatedParticleReported) {
  // A particle 1.6 H straight below a bottom-row particle: the segment (1.6 H
  // <= 2r = 1.8 H) has an empty circle but no interior face; one far away is
  // isolated.
  auto p = lattice(12, 8, 1.0, 0, 1);
  const int anchor = 5;  // bottom row, x = 5
  p.push_back({5.0, -1.6});
  p.push_back({30.0, 30.0});
  const int dangling = (int)p.size() - 2, far = (int)p.size() - 1;
  const Result res = alpha_shape::compute(p, 0.9, 1.0);
  check_consistent(p, res, 0.9);
  ASSERT_EQ(res.singular_edges.size(), 1u);
  EXPECT_EQ(res.singular_edges[0], (Seg{anchor, dangling}));
  EXPECT_EQ(res.isolated, std::vector<int>{far});
  ASSERT_EQ(res.loops.size(), 1u);
  for (int i : res.loops[0]) EXPECT_NE(i, dangling);
  expect_matches_definition(p, 0.9, 1.0);
}

TEST(AlphaShapeDegenerate, FewCollinearAndDuplicatePoints) {
  EXPECT_TRUE(alpha_shape::compute({}, 0.8, 1.0).boundary.empty());
  Result one = alpha_shape::compute({{1, 2}}, 0.8, 1.0);
  EXPECT_EQ(one.isolated, std::vector<int>{0});
  Result two = alpha_shape::compute({{0, 0}, {1.5, 0}}, 0.8, 1.0);  // 1.5 <= 1.6
  EXPECT_EQ(two.singular_edges, (std::vector<Seg>{{0, 1}}));
  EXPECT_EQ(two.boundary, two.singular_edges);
  Result far = alpha_shape::compute({{0, 0}, {1.7, 0}}, 0.8, 1.0);
  EXPECT_EQ(far.isolated, (std::vector<int>{0, 1}));
  // Collinear, unsorted, with one gap too wide: segments 0-2, 2-1 and 3 alone.
  Result line = alpha_shape::compute({{0, 0}, {2, 2}, {1, 1}, {5, 5}}, 1.0, 1.0);
  EXPECT_EQ(undirected(line.boundary), (std::vector<Seg>{{0, 2}, {1, 2}}));
  EXPECT_EQ(line.isolated, std::vector<int>{3});
  EXPECT_TRUE(line.triangles.empty() && line.loops.empty());
  // Duplicates: the result equals that of the cloud without them, with the
  // dropped indices reported.
  const auto base = lattice(10, 8, 1.0, 1e-3, 4);
  auto dup = base;
  dup.push_back(base[17]);
  dup.push_back(base[3]);
  dup.push_back(base[17]);
  const Result rb = alpha_shape::compute(base, 0.8, 1.0), rd = alpha_shape::compute(dup, 0.8, 1.0);
  const int n = (int)base.size();
  EXPECT_EQ(rd.duplicates, (std::vector<Seg>{{n, 17}, {n + 1, 3}, {n + 2, 17}}));
  EXPECT_EQ(undirected(rd.boundary), undirected(rb.boundary));
  EXPECT_EQ(rd.triangles.size(), rb.triangles.size());
  EXPECT_EQ(rd.isolated, rb.isolated);
  check_consistent(dup, rd, 0.8);
  EXPECT_NEAR(alpha_shape::smallest_distance(dup), alpha_shape::smallest_distance(base), 0);
  // Bad input.
  EXPECT_THROW(alpha_shape::compute(base, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(alpha_shape::compute(base, 0.8, -1.0), std::invalid_argument);
  EXPECT_THROW(alpha_shape::compute({{0, 0}, {NAN, 1}}, 0.8, 1.0), std::invalid_argument);
  EXPECT_THROW(alpha_shape::smallest_distance({{1, 1}, {1, 1}}), std::invalid_argument);
}

TEST(AlphaShapeSmallestDistance, MatchesBruteForce) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto p = random_cloud(700, 1.0, 1.0, seed);
    double best = INFINITY;
    for (size_t i = 0; i < p.size(); ++i)
      for (size_t j = i + 1; j < p.size(); ++j)
        best = std::min(best, std::hypot(p[i].x - p[j].x, p[i].y - p[j].y));
    EXPECT_DOUBLE_EQ(alpha_shape::smallest_distance(p), best);
  }
  EXPECT_DOUBLE_EQ(alpha_shape::smallest_distance({{0, 0}, {3, 0}, {1, 0}}), 1.0);  // collinear
}

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
int run_cli(std::vector<std::string> args, std::string* out, std::string* err) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc = alpha_shape::cli_main((int)argv.size(), argv.data());
  std::fflush(stdout);
  *out = testing::internal::GetCapturedStdout();
  *err = testing::internal::GetCapturedStderr();
  return rc;
}
}  // namespace

TEST(AlphaShapeCli, PrintsSegmentsAndSummaryAndRejectsBadLines) {
  // A unit equilateral triangle and a far particle; H defaults to 1.
  const std::string f = write_tmp("as_ok.txt", "# three + one\n0 0\n1 0  # right\n\n0.5 0.8660254037844386\n9 9\n");
  std::string out, err;
  ASSERT_EQ(run_cli({"alpha-shape", "--alpha", "0.8", f}, &out, &err), 0) << err;
  std::set<std::string> lines;
  size_t pos = 0;
  while (pos < out.size()) {
    const size_t e = out.find('\n', pos);
    lines.insert(out.substr(pos, e - pos));
    pos = e + 1;
  }
  EXPECT_EQ(lines, (std::set<std::string>{"0 1", "1 2", "2 0"}));
  // One loop: printed in walking order.
  const size_t p01 = out.find("0 1\n"), p12 = out.find("1 2\n"), p20 = out.find("2 0\n");
  EXPECT_TRUE((p01 < p12 && p12 < p20) || (p12 < p20 && p20 < p01) || (p20 < p01 && p01 < p12)) << out;
  EXPECT_NE(err.find("3 boundary segments"), std::string::npos) << err;
  EXPECT_NE(err.find("1 isolated"), std::string::npos) << err;
  // --H overrides: with H = 0.5, r = 0.4 < 0.5: nothing connects.
  ASSERT_EQ(run_cli({"alpha-shape", "--alpha", "0.8", "--H", "0.5", f}, &out, &err), 0);
  EXPECT_EQ(out, "");
  const std::string bad = write_tmp("as_bad.txt", "0 0\n1 0\n0.5 oops\n");
  EXPECT_EQ(run_cli({"alpha-shape", "--alpha", "0.8", bad}, &out, &err), 1);
  EXPECT_NE(err.find(bad + ":3: expected two finite numbers"), std::string::npos) << err;
  const std::string three = write_tmp("as_three.txt", "0 0 0\n");
  EXPECT_EQ(run_cli({"alpha-shape", "--alpha", "0.8", three}, &out, &err), 1);
  EXPECT_NE(err.find(three + ":1:"), std::string::npos) << err;
  EXPECT_NE(run_cli({"alpha-shape", f}, &out, &err), 0);                       // no --alpha
  EXPECT_NE(run_cli({"alpha-shape", "--alpha", "-1", f}, &out, &err), 0);      // bad value
  EXPECT_NE(run_cli({"alpha-shape", "--alpha", "1", "/nonexistent/x"}, &out, &err), 0);
}

TEST(AlphaShapeLoops, PinchedBodiesGiveSeparateLoopsAndOpenChainsAreRejected) {
  // Two triangles touching at particle 0 (a bow tie): two CCW loops, not a figure 8.
  const std::vector<Point> p = {{0, 0}, {1, 0}, {1, 1}, {-1, 0}, {-1, -1}};
  const std::vector<Seg> segs = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {3, 4}, {4, 0}};
  auto loops = alpha_shape::trace_loops(p, segs);
  ASSERT_EQ(loops.size(), 2u);
  for (auto& L : loops) {
    EXPECT_EQ(L.size(), 3u);
    EXPECT_GT(loop_area(p, L), 0);
    std::rotate(L.begin(), std::min_element(L.begin(), L.end()), L.end());
  }
  std::sort(loops.begin(), loops.end());
  EXPECT_EQ(loops[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(loops[1], (std::vector<int>{0, 3, 4}));
  // The same from the alpha shape of that cloud.
  const Result res = alpha_shape::compute(p, 0.9, 1.0);
  EXPECT_EQ(res.triangles.size(), 2u);
  EXPECT_EQ(res.loops.size(), 2u);
  EXPECT_THROW(alpha_shape::trace_loops(p, {{0, 1}, {1, 2}}), std::invalid_argument);
  EXPECT_THROW(alpha_shape::trace_loops(p, {{0, 7}}), std::invalid_argument);
}
