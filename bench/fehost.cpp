// bench/fehost.cpp — `make bench` figures for the FE host (issue 3):
//
//  A. Scaling: one Newton iteration (assembly, factorisation, solve) and the
//     assembly rate on an elastoplastic plane-strain block meshed with
//     distorted T3 (USER 1, the paper's tensile steel), clamped ends, 0.5 %
//     stretch in one step (most of the block yields), at 10k, 100k, 200k and
//     1M dofs, with peak memory.  Target: one Newton iteration at 200k dofs
//     <= 1 s.  Figures come from fehost::RunResult::timing (CPU and wall); the
//     machine is shared, so both are printed with the load average.
//  B. CalculiX comparison: plane-strain tension of the same distorted T3 mesh
//     in ccx (CPE3, NLGEOM, *PLASTIC table of the same power-law hardening,
//     one thread) and in fehost, with the lateral faces free (homogeneous
//     state: the force does not depend on the mesh) and, B', with clamped
//     ends (heterogeneous): wall and CPU times, ratios, iteration counts and
//     the reaction force histories side by side.  Goal: fehost >= 3x faster at
//     equal force within 1 %.
//
// Decks are generated here as FEAP deck text and run through the library API
// (parse_deck_string, solve).  BENCH_FEHOST_DECKS=DIR keeps them for the CLI.
//
// Usage: bench_fehost [--sizes 10k,100k,200k,1M] [--no-ccx] [--no-scaling]
//                     [--ccx-n N] [--ccx-steps S] [--line-search T|F]
//        bench_fehost --deck FILE [--repeat N] [--log] [--cholmod-team] [--no-ls-tangent] [--no-keep-memory]
//   --line-search T adds FEAP's LINE,,0.8 to the part-B decks (default F).
//   --deck: solves a deck (e.g. a PFEM step's, pfem run with decks_every = 1)
//   N times and prints the timing breakdown of each run (wall and CPU);
//   --log prints the Newton log, the others switch RunOptions
//   (cholmod_serial = 0, line_search_tangent = false, keep_freed_memory =
//   false) for comparison.
// Each scaling size runs in a forked child so that its peak RSS is its own.
// Exit status 1 when a fehost run fails; a missing ccx only skips part B.
#include "fehost/deck.hpp"
#include "fehost/fehost.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
// CPU seconds (user + system) of this process or of its waited-for children
double cpu_seconds(int who) {
  rusage ru{};
  getrusage(who, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}
double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // Linux: kB
}

// Paper's tensile-test material (DESIGN.md, Fig. 4): E nu sigma_iy k m
struct Mat {
  double E = 210000, nu = 0.3, sy = 300, k = 1600, m = 0.8;
};

// nx x ny quads on [0,L] x [0,H], each cut into two T3 (diagonal alternating
// in a checkerboard), interior nodes moved by up to +-dist*h in x and y
// (fixed seed).  Node (i,j) is 1 + i + (nx+1) j.
struct Block {
  int nx = 0, ny = 0;
  double L = 1, H = 1;
  std::vector<double> x, y;
  std::vector<int> t;  // 3 per element, 1-based
  int node(int i, int j) const { return 1 + i + (nx + 1) * j; }
  int numnp() const { return (nx + 1) * (ny + 1); }
  int numel() const { return static_cast<int>(t.size() / 3); }
};

Block make_block(int nx, int ny, double L, double H, double dist, unsigned seed = 12345) {
  Block b;
  b.nx = nx;
  b.ny = ny;
  b.L = L;
  b.H = H;
  const double hx = L / nx, hy = H / ny;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  b.x.resize(b.numnp());
  b.y.resize(b.numnp());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      double X = i * hx, Y = j * hy;
      const double dx = U(rng), dy = U(rng);
      if (i > 0 && i < nx) X += dist * hx * dx;
      if (j > 0 && j < ny) Y += dist * hy * dy;
      b.x[b.node(i, j) - 1] = X;
      b.y[b.node(i, j) - 1] = Y;
    }
  b.t.reserve(6 * static_cast<size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = b.node(i, j), c = b.node(i + 1, j), d = b.node(i + 1, j + 1),
                e = b.node(i, j + 1);
      if ((i + j) % 2 == 0) {
        b.t.insert(b.t.end(), {a, c, d, a, d, e});
      } else {
        b.t.insert(b.t.end(), {a, c, e, c, d, e});
      }
    }
  return b;
}

// Boundary conditions of the two problems.
//  tension:   left face u_x = 0, node (0,0) also u_y = 0, right face u_x = du
//             (homogeneous plane-strain tension, lateral faces free)
//  clamped:   left face fixed, right face u_x = du, u_y = 0 (heterogeneous:
//             plasticity starts at the clamped corners)
enum class Bc { tension, clamped };

void append_number(std::string& s, double v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.15g", v);
  s.append(buf, n);
}
void append_int(std::string& s, long v) {
  char buf[24];
  const int n = std::snprintf(buf, sizeof buf, "%ld", v);
  s.append(buf, n);
}

// FEAP deck text.  nsteps equal steps of PROP = t to u_x = du on the right
// face; at most `iters` Newton iterations per step.
struct Solution {
  int nsteps = 1, iters = 12;  // load steps, Newton iterations allowed per step
  bool line_search = false;    // LINE,,0.8
  double tol = 0;              // TOL,,tol (0: FEAP's default 1e-16 on the energy norm)
  bool reac_each_step = false; // REAC output frame after every step
  bool stre_at_end = false;     // STRE,NODE at the end (isw = 8 projection)
};

std::string feap_deck(const Block& b, const Mat& mt, Bc bc, double du, const Solution& so) {
  std::string d;
  d.reserve(static_cast<size_t>(b.numnp()) * 48 + static_cast<size_t>(b.numel()) * 40 + 4096);
  d += "FEAP * * bench block, plane strain, distorted T3, USER 1\n  ";
  append_int(d, b.numnp());
  d += ",";
  append_int(d, b.numel());
  d += ",1,2,2,3\n\nMATErial,1\n  USER,1\n  ";
  for (double v : {mt.E, mt.nu, mt.sy, mt.k}) {
    append_number(d, v);
    d += ",";
  }
  append_number(d, mt.m);
  d += "\n\nCOORdinates\n";
  for (int n = 0; n < b.numnp(); ++n) {
    d += "  ";
    append_int(d, n + 1);
    d += ",0,";
    append_number(d, b.x[n]);
    d += ",";
    append_number(d, b.y[n]);
    d += "\n";
  }
  d += "\nELEMents\n";
  for (int e = 0; e < b.numel(); ++e) {
    d += "  ";
    append_int(d, e + 1);
    d += ",0,1,";
    append_int(d, b.t[3 * e]);
    d += ",";
    append_int(d, b.t[3 * e + 1]);
    d += ",";
    append_int(d, b.t[3 * e + 2]);
    d += "\n";
  }
  d += "\nBOUNdary\n";  // left face: first boundary group
  for (int j = 0; j <= b.ny; ++j) {
    d += "  ";
    append_int(d, b.node(0, j));
    d += (bc == Bc::clamped || j == 0) ? ",0,1,1\n" : ",0,1,0\n";
  }
  d += "\nBOUNdary\n";  // right face: second boundary group, its r1 is the force
  for (int j = 0; j <= b.ny; ++j) {
    d += "  ";
    append_int(d, b.node(b.nx, j));
    d += bc == Bc::clamped ? ",0,1,1\n" : ",0,1,0\n";
  }
  d += "\nDISPlacement\n";
  for (int j = 0; j <= b.ny; ++j) {
    d += "  ";
    append_int(d, b.node(b.nx, j));
    d += ",0,";
    append_number(d, du);
    d += ",0\n";
  }
  d += "\nEND\n\nBATCh\n  PROP,,1\n";
  if (so.line_search) d += "  LINE,,0.8\n";  // FEAP's energy line search
  if (so.tol > 0) {
    d += "  TOL,,";
    append_number(d, so.tol);
    d += "\n";
  }
  d += "  DT,,";
  append_number(d, 1.0 / so.nsteps);
  d += "\n  LOOP,,";
  append_int(d, so.nsteps);
  d += "\n    TIME\n    LOOP,,";
  append_int(d, so.iters);
  d += "\n      TANG,,1\n    NEXT\n";
  if (so.reac_each_step) d += "    REAC\n";
  d += "  NEXT\n";
  if (so.stre_at_end) d += "  STRE,NODE\n";
  d += "END\n  1,1,0.0,1.0e6,0.0,1.0,0.0,0.0,0.0\n\nSTOP\n";
  return d;
}

// Sum of the x reactions on the right face.
double right_force(const Block& b, const fehost::RunResult& r) {
  double f = 0;
  for (int j = 0; j <= b.ny; ++j) f += r.reaction(0, b.node(b.nx, j) - 1);
  return f;
}

// ---------------------------------------------------------------- A. scaling

struct SizeResult {
  int nx = 0, ny = 0, numel = 0, dofs = 0;
  int iterations = 0;
  double t_parse = 0, t_solve = 0, rss_mb = 0;
  bool ok = false;
};

bool run_size(int target_dofs) {
  // square-ish block, 2 (nx+1)(ny+1) ~ target
  const int n = static_cast<int>(std::lround(std::sqrt(target_dofs / 2.0))) - 1;
  const Block b = make_block(n, n, 1.0, 1.0, 0.2);
  const Mat mt;
  // clamped block stretched 0.5 %: past first yield (sy/E = 0.14 %) in most of
  // the block, so the timed iterations run the plastic return mapping.
  const auto t0 = Clock::now();
  const std::string text = feap_deck(b, mt, Bc::clamped, 0.005, Solution{1, 12, false, 0, false, true});
  if (const char* dir = std::getenv("BENCH_FEHOST_DECKS")) {  // keep the deck for the CLI
    std::ofstream(std::string(dir) + "/bench_block_" + std::to_string(2 * b.numnp()) + ".inp") << text;
  }
  const fehost::Deck deck = fehost::parse_deck_string(text, "bench_block.inp");
  const double t_parse = seconds_since(t0);
  fehost::RunOptions opt;
  opt.write_outputs = false;
  opt.quiet = true;
  const auto t1 = Clock::now();
  const double c1 = cpu_seconds(RUSAGE_SELF);
  const fehost::RunResult r = fehost::solve(deck, opt);
  const double t_solve = seconds_since(t1), c_solve = cpu_seconds(RUSAGE_SELF) - c1;
  int its = 0;
  for (int k : r.newton_iterations) its += k;
  const int dofs = 2 * b.numnp();
  const fehost::Timing& tm = r.timing;
  auto avg = [](double t, long n) { return n > 0 ? t / n : 0.0; };
  const double ta = avg(tm.assemble, tm.assemblies), tf = avg(tm.factor, tm.factorizations),
               ts = avg(tm.solve, tm.solves);
  const double ca = avg(tm.cpu_assemble, tm.assemblies), cf = avg(tm.cpu_factor, tm.factorizations),
               cs = avg(tm.cpu_solve, tm.solves);
  std::printf("  %8d %8d %s %3d | CPU  %7.3f %7.3f %7.3f %8.3f | %6.2f | %6.2f %6.2f %7.2f %5.2f | %9ld %7.0f\n",
              dofs, b.numel(), r.ok ? "ok  " : "FAIL", its, ca, cf, cs, ca + cf + cs,
              ca > 0 ? b.numel() / ca / 1e6 : 0.0, t_parse, tm.setup, t_solve,
              t_solve > 0 ? c_solve / t_solve : 0.0, r.nnz, peak_rss_mb());
  std::printf("  %8s %8s %4s %3s | wall %7.3f %7.3f %7.3f %8.3f | %6.2f | nnz(L) %.3g, %.3g Gflop per "
              "factorisation, %.2f Gflop/s CPU\n", "", "", "", "", ta, tf, ts, ta + tf + ts,
              ta > 0 ? b.numel() / ta / 1e6 : 0.0, r.factor_nnz, r.factor_flops * 1e-9,
              cf > 0 ? r.factor_flops * 1e-9 / cf : 0.0);
  if (std::abs(dofs - 200000) < 5000)
    std::printf("  %8s %8s %4s %3s | target one Newton iteration at 200k dofs <= 1 s: %.2f s CPU (%s), "
                "%.2f s wall (%s)\n", "", "", "", "", ca + cf + cs, ca + cf + cs <= 1.0 ? "met" : "NOT met",
                ta + tf + ts, ta + tf + ts <= 1.0 ? "met" : "not met at this load");
  // evidence that the timed iterations are elastoplastic: nodes with psi > 0
  if (r.nodal.rows() > 10 && r.nodal.cols() > 0) {
    long plastic = 0;
    for (int n = 0; n < r.nodal.cols(); ++n) plastic += r.nodal(10, n) > 0.0;
    std::printf("  %8s %8s %4s %3s | plastic nodes (psi > 0) %.1f %%, max psi %.4f\n", "", "", "", "",
                100.0 * plastic / r.nodal.cols(), r.nodal.row(10).maxCoeff());
  }
  if (!r.ok) std::printf("     (%s)\n", r.message.c_str());
  if (std::getenv("BENCH_FEHOST_DEBUG"))
    std::printf("     timing: setup %.4f assemble %.4f/%ld factor %.4f/%ld solve %.4f/%ld output %.4f total %.4f "
                "element calls %ld, solver %s\n",
                tm.setup, tm.assemble, tm.assemblies, tm.factor, tm.factorizations, tm.solve, tm.solves,
                tm.output, tm.total, tm.element_calls, r.linear_solver.c_str());
  std::fflush(stdout);
  return r.ok;
}

// ----------------------------------------------------------------- B. ccx

std::string ccx_deck(const Block& b, const Mat& mt, Bc bc, double du, int nsteps) {
  std::string d;
  d += "*HEADING\nplane-strain tension, distorted CPE3, same mesh as the fehost deck\n";
  d += "*NODE, NSET=NALL\n";
  for (int n = 0; n < b.numnp(); ++n) {
    append_int(d, n + 1);
    d += ", ";
    append_number(d, b.x[n]);
    d += ", ";
    append_number(d, b.y[n]);
    d += "\n";
  }
  d += "*ELEMENT, TYPE=CPE3, ELSET=EALL\n";
  for (int e = 0; e < b.numel(); ++e) {
    append_int(d, e + 1);
    for (int a = 0; a < 3; ++a) {
      d += ", ";
      append_int(d, b.t[3 * e + a]);
    }
    d += "\n";
  }
  auto nset = [&](const char* name, int i) {
    d += "*NSET, NSET=";
    d += name;
    d += "\n";
    for (int j = 0; j <= b.ny; ++j) {
      append_int(d, b.node(i, j));
      d += (j % 8 == 7 || j == b.ny) ? "\n" : ", ";
    }
  };
  nset("LEFT", 0);
  nset("RIGHT", b.nx);
  d += "*MATERIAL, NAME=J2\n*ELASTIC\n";
  append_number(d, mt.E);
  d += ", ";
  append_number(d, mt.nu);
  // true (Cauchy/Kirchhoff: same at isochoric flow) stress vs equivalent plastic
  // strain, sampled geometrically so that linear interpolation of psi^m is
  // within 1e-3 of the law (m < 1 has an infinite slope at psi = 0)
  d += "\n*PLASTIC\n";
  append_number(d, mt.sy);
  d += ", 0\n";
  const int npt = 120;
  const double p0 = 1e-7, p1 = 5.0;
  for (int i = 0; i < npt; ++i) {
    const double psi = p0 * std::pow(p1 / p0, double(i) / (npt - 1));
    append_number(d, mt.sy + mt.k * std::pow(psi, mt.m));
    d += ", ";
    append_number(d, psi);
    d += "\n";
  }
  d += "*SOLID SECTION, ELSET=EALL, MATERIAL=J2\n1.\n";
  d += "*STEP, NLGEOM, INC=100000\n*STATIC, DIRECT\n";
  append_number(d, 1.0 / nsteps);
  d += bc == Bc::clamped ? ", 1.0\n*BOUNDARY\nLEFT, 1, 2, 0\nRIGHT, 2, 2, 0\nRIGHT, 1, 1, "
                         : ", 1.0\n*BOUNDARY\nLEFT, 1, 1, 0\n1, 2, 2, 0\nRIGHT, 1, 1, ";
  append_number(d, du);
  d += "\n*NODE PRINT, NSET=RIGHT, TOTALS=ONLY\nRF\n*END STEP\n";
  return d;
}

// (time, fx) pairs from ccx's .dat "total force (fx,fy,fz) for set RIGHT and time T"
std::vector<std::pair<double, double>> read_ccx_totals(const std::string& path) {
  std::vector<std::pair<double, double>> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto k = line.find("total force (fx,fy,fz) for set RIGHT and time");
    if (k == std::string::npos) continue;
    const double t = std::atof(line.c_str() + k + std::strlen("total force (fx,fy,fz) for set RIGHT and time"));
    std::string vals;
    while (std::getline(in, vals))
      if (vals.find_first_not_of(" \t\r") != std::string::npos) break;
    double fx = 0;
    std::istringstream(vals) >> fx;
    out.emplace_back(t, fx);
  }
  return out;
}

bool have_ccx() { return std::system("command -v ccx >/dev/null 2>&1") == 0; }

// false when fehost fails (a missing ccx only skips the comparison)
bool ccx_compare(int n, int nsteps, Bc bc, double du, bool line_search) {
  if (bc == Bc::tension)
    std::printf("\nB. CalculiX comparison: homogeneous plane-strain tension (lateral faces free), stretch %g\n",
                1 + du);
  else
    std::printf("\nB'. CalculiX comparison: plane-strain tension with clamped ends (heterogeneous), stretch %g\n",
                1 + du);
  if (!have_ccx()) {
    std::printf("  ccx not found on PATH (Debian package calculix-ccx): comparison skipped\n");
    return true;
  }
  const Block b = make_block(n, n, 1.0, 1.0, 0.2);
  const Mat mt;
  std::printf("  block 1 x 1, %d x %d quads -> %d distorted T3, %d nodes, %d dofs; %d equal steps\n",
              n, n, b.numel(), b.numnp(), 2 * b.numnp(), nsteps);
  std::printf("  material E=%g nu=%g sigma_y = %g + %g psi^%g (ccx: *PLASTIC table, 121 points)\n",
              mt.E, mt.nu, mt.sy, mt.k, mt.m);
  std::printf("  fehost Newton: %s\n", line_search ? "FEAP's energy line search LINE,,0.8 (--line-search T)"
                                                    : "full Newton steps, no line search (--line-search F)");

  // fehost: deck text -> parse -> solve, in process.  Twice: with FEAP's
  // default Newton tolerance (energy 1e-16 of the first iteration's, i.e. the
  // residual down ~1e-8) and with TOL,,1e-10 (residual ~1e-5), which is still
  // far stricter than ccx's default (residual <= 0.5 % of the mean force).
  struct FeRun {
    double tol, wall, cpu, force;
    int its;
    fehost::RunResult r;
  };
  std::vector<FeRun> fe;
  for (double tol : {0.0, 1e-10}) {
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds(RUSAGE_SELF);
    const std::string text = feap_deck(b, mt, bc, du, Solution{nsteps, 25, line_search, tol, false});
    if (const char* dir = std::getenv("BENCH_FEHOST_DECKS"))
      std::ofstream(std::string(dir) + (bc == Bc::tension ? "/tension_" : "/clamped_") + std::to_string(n) +
                    ".inp") << text;
    const fehost::Deck deck = fehost::parse_deck_string(text, "tension.inp");
    fehost::RunOptions opt;
    opt.write_outputs = false;
    opt.quiet = true;
    fehost::RunResult r = fehost::solve(deck, opt);
    const double wall = seconds_since(t0), cpu = cpu_seconds(RUSAGE_SELF) - c0;
    if (!r.ok) {
      std::printf("  fehost FAILED: %s\n", r.message.c_str());
      return false;
    }
    int its = 0;
    for (int k : r.newton_iterations) its += k;
    fe.push_back(FeRun{tol, wall, cpu, right_force(b, r), its, std::move(r)});
  }

  // ccx in a temp dir, one thread
  char tmpl[] = "/tmp/pfemcut_ccx_XXXXXX";
  if (!mkdtemp(tmpl)) {
    std::printf("  cannot create a temp dir: comparison skipped\n");
    return true;
  }
  const std::string dir = tmpl;
  {
    std::ofstream f(dir + "/tension.inp");
    f << ccx_deck(b, mt, bc, du, nsteps);
  }
  const std::string cmd = "cd " + dir +
                          " && OMP_NUM_THREADS=1 CCX_NPROC_STIFFNESS=1 CCX_NPROC_EQUATION_SOLVER=1 "
                          "ccx -i tension > ccx.log 2>&1";
  const auto t2 = Clock::now();
  const double c2 = cpu_seconds(RUSAGE_CHILDREN);
  const int rc = std::system(cmd.c_str());
  const double t_ccx = seconds_since(t2), c_ccx = cpu_seconds(RUSAGE_CHILDREN) - c2;
  const auto tot = read_ccx_totals(dir + "/tension.dat");
  if (rc != 0 || tot.empty()) {
    std::printf("  ccx failed (rc %d); log kept in %s/ccx.log\n", rc, dir.c_str());
    return true;
  }
  const double f_ccx = tot.back().second;
  for (const FeRun& f : fe) {
    const fehost::Timing& tm = f.r.timing;
    std::printf("  fehost TOL %-7s wall %7.2f s  CPU %7.2f s  force F_x(right face) = %.6g N/mm   "
                "%3d Newton iterations (%d cutbacks); CPU assembly %.2f s, factorisation %.2f s, solve %.2f s\n",
                f.tol > 0 ? "1e-10" : "default", f.wall, f.cpu, f.force, f.its, f.r.cutbacks, tm.cpu_assemble,
                tm.cpu_factor, tm.cpu_solve);
  }
  int ccx_its = 0;
  {
    std::ifstream lg(dir + "/ccx.log");
    std::string line;
    while (std::getline(lg, line))
      if (line.find(" iteration ") != std::string::npos && line.find("increment") == std::string::npos) ++ccx_its;
  }
  std::printf("  ccx                wall %7.2f s  CPU %7.2f s  force F_x(right face) = %.6g N/mm   "
              "%3d iterations (one thread, SPOOLES, default convergence criteria)\n",
              t_ccx, c_ccx, f_ccx, ccx_its);
  for (const FeRun& f : fe)
    std::printf("  fehost TOL %-7s vs ccx: speed-up wall %.2fx, CPU %.2fx, per iteration (CPU) %.2fx "
                "(goal >= 3x); force %+.3f %% (goal within 1 %%)\n",
                f.tol > 0 ? "1e-10" : "default", t_ccx / f.wall, f.cpu > 0 ? c_ccx / f.cpu : 0.0,
                (ccx_its > 0 && f.its > 0 && f.cpu > 0) ? (c_ccx / ccx_its) / (f.cpu / f.its) : 0.0,
                100.0 * (f.force / f_ccx - 1.0));
  // force history side by side: fehost's per-step group reactions (right face
  // = second BOUNdary group) against ccx's per-increment totals, same mesh
  const auto& steps = fe.front().r.steps;
  if (tot.size() >= 5 && !steps.empty()) {
    const size_t stride = tot.size() / 5;
    std::printf("  force history F_x [N/mm]   t:");
    for (size_t k = stride - 1; k < tot.size(); k += stride) std::printf(" %9.2f", tot[k].first);
    std::printf("\n  %-28s", "ccx");
    for (size_t k = stride - 1; k < tot.size(); k += stride) std::printf(" %9.2f", tot[k].second);
    std::printf("\n  %-28s", "fehost (TOL default)");
    double worst = 0;
    for (size_t k = stride - 1; k < tot.size(); k += stride) {
      double v = NAN;
      for (const auto& st : steps)
        if (std::fabs(st.time - tot[k].first) < 1e-9 && st.group_reaction.cols() > 1) v = st.group_reaction(0, 1);
      std::printf(" %9.2f", v);
      if (std::isfinite(v)) worst = std::max(worst, std::fabs(v / tot[k].second - 1.0));
    }
    std::printf("\n  largest force difference along the path: %.3f %%\n", 100.0 * worst);
  }
  std::string rm = "rm -rf " + dir;
  if (std::system(rm.c_str()) != 0) std::printf("  (could not remove %s)\n", dir.c_str());
  return true;
}

std::vector<int> parse_sizes(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    double mult = 1;
    if (!tok.empty() && (tok.back() == 'k' || tok.back() == 'K')) mult = 1e3, tok.pop_back();
    if (!tok.empty() && (tok.back() == 'm' || tok.back() == 'M')) mult = 1e6, tok.pop_back();
    out.push_back(static_cast<int>(std::atof(tok.c_str()) * mult));
  }
  return out;
}

// LINE,,0.8 in the CalculiX-comparison decks by default?  No: since the J2
// yield check has a relative tolerance (elmt/j2_material.cpp) both decks take
// the same Newton iterations with and without it, and the line search's extra
// residual assemblies cost ~0.7-2 s CPU (measured 2026-12-14, 20k dofs).
// The scaling decks run one plastic step without it.
constexpr bool LINE_DEFAULT = false;

}  // namespace

// --deck FILE: the breakdown of RunResult::timing, N runs
int run_deck(const std::string& path, int repeat, const fehost::RunOptions& base) {
  const fehost::Deck d = fehost::parse_deck_file(path);
  std::printf("deck %s (load average %s)\n", path.c_str(), load_average().c_str());
  std::printf("  run  its facts assem | wall: setup  assem factor  solve output  total | cpu: assem factor  solve  "
              "total\n");
  int rc = 0;
  for (int k = 0; k < repeat; ++k) {
    fehost::RunOptions opt = base;
    opt.write_outputs = false;
    const fehost::RunResult r = fehost::solve(d, opt);
    int its = 0;
    for (int n : r.newton_iterations) its += n;
    const fehost::Timing& t = r.timing;
    std::printf("  %3d %4d %5ld %5ld | %11.3f %6.3f %6.3f %6.3f %6.3f %6.3f | %10.3f %6.3f %6.3f %6.3f%s\n", k + 1,
                its, t.factorizations, t.assemblies, t.setup, t.assemble, t.factor, t.solve, t.output, t.total,
                t.cpu_assemble, t.cpu_factor, t.cpu_solve, t.cpu_total, r.ok ? "" : "  FAILED");
    if (!r.ok) rc = 1;
  }
  return rc;
}

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--deck") {
      int repeat = 3;
      fehost::RunOptions opt;
      opt.quiet = true;
      for (int j = 1; j < argc; ++j) {
        const std::string a = argv[j];
        if (a == "--repeat" && j + 1 < argc) repeat = std::atoi(argv[j + 1]);
        if (a == "--log") opt.quiet = false;
        if (a == "--cholmod-team") opt.cholmod_serial = 0;
        if (a == "--no-ls-tangent") opt.line_search_tangent = false;
        if (a == "--no-keep-memory") opt.keep_freed_memory = false;
      }
      return run_deck(argv[i + 1], repeat, opt);
    }
  std::vector<int> sizes = {10000, 100000, 200000, 1000000};
  bool do_ccx = true, do_scaling = true, failed = false;
  int ccx_n = 100, ccx_steps = 20;
  bool line_search = LINE_DEFAULT;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc) sizes = parse_sizes(argv[++i]);
    else if (a == "--no-ccx") do_ccx = false;
    else if (a == "--no-scaling") do_scaling = false;
    else if (a == "--ccx-n" && i + 1 < argc) ccx_n = std::atoi(argv[++i]);
    else if (a == "--ccx-steps" && i + 1 < argc) ccx_steps = std::atoi(argv[++i]);
    else if (a == "--line-search" && i + 1 < argc && (argv[i + 1][0] == 'T' || argv[i + 1][0] == 'F'))
      line_search = argv[++i][0] == 'T';
    else {
      std::fprintf(stderr, "usage: %s [--sizes 10k,100k,200k,1M] [--no-ccx] [--no-scaling] "
                           "[--ccx-n N] [--ccx-steps S] [--line-search T|F]\n"
                           "       %s --deck FILE [--repeat N] [--log] [--cholmod-team] [--no-ls-tangent] [--no-keep-memory]\n"
                           "  --line-search T|F: FEAP's LINE,,0.8 in the CalculiX-comparison decks (default %s)\n",
                   argv[0], argv[0], LINE_DEFAULT ? "T" : "F");
      return 2;
    }
  }
  if (do_scaling) {
    std::printf("A. fehost scaling: clamped plane-strain block, distorted T3, USER 1 "
                "(E=210000 nu=0.3 sy=300 k=1600 m=0.8), 0.5 %% stretch in one plastic step\n"
                "   load average at start: %s (2 cores; wall times grow with the load, CPU/wall shows it)\n"
                "   seconds per Newton iteration = assembly (isw 3 + scatter) + factorisation + solve,\n"
                "   as process CPU time (first row) and wall time (second row); assembly rate in M elements/s\n",
                load_average().c_str());
    std::printf("      dofs       T3       its |       assem  factor   solve one-iter | Mel/s |  parse  setup "
                "run-wall CPU/w |       nnz  RSS MB\n");
    for (int dofs : sizes) {
      std::fflush(stdout);
      const pid_t pid = fork();
      if (pid == 0) {
        const bool ok = run_size(dofs);
        std::fflush(stdout);
        _exit(ok ? 0 : 1);
      }
      int status = 0;
      waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::printf("  %8d dofs: FAILED (status %d)\n", dofs, status);
        failed = true;
      }
    }
  }
  if (do_ccx) {
    failed = !ccx_compare(ccx_n, ccx_steps, Bc::tension, 0.2, line_search) || failed;
    failed = !ccx_compare(ccx_n, ccx_steps, Bc::clamped, 0.1, line_search) || failed;
    if (have_ccx())
      std::printf("  Model differences (why the forces differ by a few tenths of a per cent):\n"
                "  fehost USER 1 = Hencky-strain J2, exponential-map update of F_p, Kirchhoff stress linear in\n"
                "  the elastic log strain (paper eqs. 16-23), one-point T3; ccx = its own multiplicative\n"
                "  finite-strain J2 (Simo-type hyperelastic elastic part), CPE3 expanded internally to 3D\n"
                "  wedges with plane-strain constraints, hardening as a piecewise-linear table of true stress\n"
                "  vs equivalent plastic strain (121 geometric points, interpolation error < 1e-3 of the law).\n"
                "  Newton: fehost to FEAP's energy tolerance (or TOL,,1e-10) %s, starting\n"
                "  each step from the tangent at t_n (elastic at a zero increment); ccx with its own predictor\n"
                "  and default criteria (residual <= 0.5 %% of the mean force), ~2 iterations per increment.\n",
                line_search ? "with FEAP's line search" : "with full Newton steps");
  }
  return failed ? 1 : 0;
}
