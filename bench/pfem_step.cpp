// bench/pfem_step.cpp — the time of a PFEM cutting step, broken into alpha
// shape, meshing, boundary conditions + contact candidates, deck build (the
// fehost::Deck in memory), deck format (its text: paid only for the decks that
// are kept, decks_every), fehost setup / assembly / factorisation / solve /
// rest (isw 8 projection, reactions), and the particle update (+ forces and
// penetration, as the driver does), at about 5k, 20k and 100k particles, with
// the peak resident memory (getrusage).  Target (issue 4): a 20k-particle
// cutting step <= 0.3 s on this machine.
//
// The step: the paper's cutting material and tool (inputs/cutting.case) on a
// 5 x 2 mm workpiece, lattice spacing h chosen for the particle count, tool
// touching the workpiece (gap 0); an untimed warm-up step indents it by 1.5 h
// and an untimed regular step follows (so that every timed step has a last
// step's motion for its predictor, as the driver's steps after the first),
// then `kSteps` consecutive timed steps (remesh included, the driver's code
// path: build_mesh, make_bc, contact_candidates, predictor_rates, build_deck,
// solve_deck, update_particles) drive h/10 each (as inputs/cutting.case).  Row "1" is
// the first of them; row "mean" the mean over all of them (one step is noisy:
// remeshing changes the contact set and the Newton count from step to step).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "fehost/deck.hpp"
#include "pfem_driver/run.hpp"
#include "pfem_driver/step.hpp"

using namespace pfem_driver;
using clk = std::chrono::steady_clock;

static double since(clk::time_point t) { return std::chrono::duration<double>(clk::now() - t).count(); }

static double peak_mb() {
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

namespace {

constexpr int kSteps = 5;

struct Parts {
  double alpha = 0, mesh = 0, bc = 0, build = 0, format = 0, setup = 0, assem = 0, factor = 0, solve = 0,
         rest = 0, update = 0, step = 0, newton = 0, cutbacks = 0;
  void add(const Parts& o) {
    alpha += o.alpha, mesh += o.mesh, bc += o.bc, build += o.build, format += o.format, setup += o.setup;
    assem += o.assem, factor += o.factor, solve += o.solve, rest += o.rest, update += o.update, step += o.step;
    newton += o.newton, cutbacks += o.cutbacks;
  }
  void scale(double s) {
    alpha *= s, mesh *= s, bc *= s, build *= s, format *= s, setup *= s, assem *= s, factor *= s, solve *= s;
    rest *= s, update *= s, step *= s, newton *= s, cutbacks *= s;
  }
};

void row(size_t n, double h, size_t elements, const char* which, const Parts& t, const char* solver,
         bool target) {
  std::printf("%9zu %7.4f %8zu %4s %6.1f %3.0f %15s | %6.3f %6.3f %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f %6.3f "
              "%6.3f | %6.3f | %6.3f %6s | %7.0f\n",
              n, h, elements, which, t.newton, t.cutbacks, solver, t.alpha, t.mesh, t.bc, t.build, t.format, t.setup,
              t.assem, t.factor, t.solve, t.rest, t.update, t.step, target ? (t.step <= 0.3 ? "met" : "MISSED") : "",
              peak_mb());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // optional arguments: the particle counts to run (default 5000 20000 100000)
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {5000, 20000, 100000};
  double mean20k = -1;
  std::printf("PFEM cutting steps (paper's cutting material, tool engaged, du = h/10): the first timed step and the "
              "mean of %d consecutive steps\n",
              kSteps);
  std::printf("%9s %7s %8s %4s %6s %3s %15s | %6s %6s %6s %6s %6s | %6s %6s %6s %6s %6s | %6s | %6s %6s | %7s\n",
              "particles", "h [mm]", "elements", "step", "newton", "cut", "linear solver", "alpha", "mesh", "bc",
              "build", "format", "setup", "assem", "factor", "solve", "rest", "update", "step", "target",
              "peak MB");
  for (int target : sizes) {
    const double h = std::sqrt(5.0 * 2.0 / (target * std::sqrt(3.0) / 2));
    std::ostringstream s;
    s << "[case]\nproblem = cutting\n[material]\nE = 210000\nnu = 0.3\nsy = 235\nk = 2100\nm = 1\n"
         "[pfem]\nalpha = 0.8\n[geometry]\nh = "
      << h
      << "\nlength = 5\nheight = 2\n[tool]\ndepth_of_cut = 0.5\nrake_angle = 10\nclearance_angle = 7\n"
         "edge_radius = 0.02\nsize = 1.5\ngap = 0\n[drive]\ntotal = 1\nsteps = 1\n";
    Case c = parse_case_string(s.str(), "bench.case");
    Particles p = make_particles(c);
    pfem_contact_params tool = contact_params(c, p);
    const double du = h / 10;  // as in inputs/cutting.case

    // warm-up (not timed): indent the tool by 1.5 h in 3 increments, so that the
    // timed steps start from a remeshed, plastically deformed, contacting state,
    // then one regular step
    double u = 1.5 * h;
    {
      Mesh m0 = build_mesh(p, c.alpha);
      Case cw = c;
      cw.drive.substeps = 3;
      DeckSpec w;
      w.step = 0;
      w.du = 1.5 * h;
      w.tool = &tool;
      w.contact = contact_candidates(cw, p, m0, tool, w.du);
      Bc bw = make_bc(cw, p, m0, w.du, 0, 0, {});
      fehost::RunResult r0 = solve_deck(build_deck(cw, p, m0, bw, w, "warmup.inp"));
      if (!r0.ok) {
        std::printf("%9zu: warm-up step failed: %s\n", p.size(), r0.message.c_str());
        return 1;
      }
      update_particles(p, m0, r0);
    }
    Parts mean;
    for (int k = 0; k <= kSteps; ++k) {  // k = 0: the untimed regular step
      Parts t;
      const auto t_step = clk::now();
      auto t0 = clk::now();
      std::vector<alpha_shape::Point> pts(p.size());
      for (size_t i = 0; i < p.size(); ++i) pts[i] = {p.x[i].x(), p.x[i].y()};
      alpha_shape::Result shape = alpha_shape::compute(pts, c.alpha, p.H);
      t.alpha = since(t0);
      t0 = clk::now();
      Mesh m = mesh_of(std::move(shape), p.size());  // build_mesh = alpha shape + mesh_of
      t.mesh = since(t0);

      t0 = clk::now();
      DeckSpec spec;
      spec.step = k;
      spec.u0 = u;
      spec.du = du;
      spec.tool = &tool;
      Bc bc = make_bc(c, p, m, du, 0, 0, {});
      spec.contact = contact_candidates(c, p, m, tool, du);
      spec.predictor = predictor_rates(p, du);
      t.bc = since(t0);
      t0 = clk::now();
      const fehost::Deck d = build_deck(c, p, m, bc, spec, "bench.inp");
      t.build = since(t0);
      const double t_before_format = since(t_step);
      t0 = clk::now();
      {
        const std::string text = fehost::format_deck(d);  // what a kept deck costs on top (not in `step`)
        if (text.empty()) return 1;
      }
      t.format = since(t0);
      const auto t_after_format = clk::now();

      t0 = clk::now();
      fehost::RunResult r = solve_deck(d);
      const double t_fehost = since(t0);
      if (!r.ok) {
        std::printf("%9zu: step %d failed: %s\n", p.size(), k, r.message.c_str());
        return 1;
      }
      t.setup = r.timing.setup;
      t.assem = r.timing.assemble;
      t.factor = r.timing.factor;
      t.solve = r.timing.solve;
      t.rest = t_fehost - (t.setup + t.assem + t.factor + t.solve);
      t0 = clk::now();
      const Forces F = measure_forces(c, p, m, r, spec);
      update_particles(p, m, r, du);
      const double pen = max_penetration(p, m, tool);
      t.update = since(t0);
      t.step = t_before_format + since(t_after_format);
      for (int it : r.newton_iterations) t.newton += it;
      t.cutbacks = r.cutbacks;
      u += du;
      if (!(F.rx > 0) || !(pen >= 0)) {
        std::printf("%9zu: step %d: no cutting force (F_c = %g)\n", p.size(), k, F.rx);
        return 1;
      }
      if (k == 0) continue;
      if (k == 1) row(p.size(), h, m.tri.size(), "1", t, r.linear_solver.c_str(), target == 20000);
      mean.add(t);
      if (k == kSteps) {
        mean.scale(1.0 / kSteps);
        if (target == 20000) mean20k = mean.step;
        row(p.size(), h, m.tri.size(), "mean", mean, r.linear_solver.c_str(), target == 20000);
      }
    }
  }
  std::printf(
      "columns in seconds; bc = make_bc + contact_candidates; build = the step's fehost::Deck in memory "
      "(build_deck); format = its text (fehost::format_deck), paid only for a kept deck (decks_every, failed "
      "steps) and not in `step`; setup / assem / factor / solve = fehost::Timing (assem = element loops and "
      "scatter over all Newton iterations, factor = sparse factorisations, solve = triangular solves), rest = "
      "the remainder of fehost::solve (isw 8 projection, reactions); update = update_particles + forces + "
      "penetration; step = wall time of the whole step; newton = Newton iterations (mean: per step); target: "
      "the 20k step <= 0.3 s (issue 4); peak MB = the process's peak resident memory so far\n");
  if (mean20k >= 0)
    std::printf("target (issue 4): a 20k-particle cutting step <= 0.3 s: mean of %d steps %.3f s: %s\n", kSteps,
                mean20k, mean20k <= 0.3 ? "met" : "MISSED");
  return 0;
}
