// alpha_shape/alpha_shape.cpp — the only translation unit of this stage that
// includes CGAL: Delaunay triangulation + one pass at fixed r (paper, Sec. 2).
#include "alpha_shape/alpha_shape.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace alpha_shape {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;     // particle index
using Fb = CGAL::Triangulation_face_base_with_info_2<double, K>;    // squared circumradius
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using DT = CGAL::Delaunay_triangulation_2<K, Tds>;
using P2 = K::Point_2;

void check_finite(const std::vector<Point>& pts) {
  for (size_t i = 0; i < pts.size(); ++i)
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y))
      throw std::invalid_argument("alpha_shape: particle " + std::to_string(i) +
                                  " has a non-finite coordinate");
}

// Indices sorted lexicographically by (x, y); for collinear points this is the
// order along the line.
std::vector<int> lex_order(const std::vector<Point>& pts) {
  std::vector<int> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return pts[a].x < pts[b].x || (pts[a].x == pts[b].x && pts[a].y < pts[b].y);
  });
  return idx;
}

bool same(const Point& a, const Point& b) { return a.x == b.x && a.y == b.y; }

double dist2(const Point& a, const Point& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

void build(DT& dt, const std::vector<Point>& pts) {
  std::vector<std::pair<P2, int>> in;
  in.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) in.emplace_back(P2(pts[i].x, pts[i].y), (int)i);
  dt.insert(in.begin(), in.end());  // spatial sort + hierarchy-free insertion
}

// Particles that CGAL merged: (dropped, kept), kept = smallest index of the group.
// Also rewrites the vertex infos so that every vertex carries the smallest index.
std::vector<std::array<int, 2>> duplicates_of(DT& dt, const std::vector<Point>& pts) {
  std::vector<std::array<int, 2>> dups;
  if (dt.number_of_vertices() == pts.size()) return dups;
  std::vector<int> idx = lex_order(pts);
  for (size_t k = 0; k < idx.size();) {
    size_t e = k + 1;
    while (e < idx.size() && same(pts[idx[e]], pts[idx[k]])) ++e;
    if (e - k > 1) {
      int kept = idx[k];
      for (size_t m = k; m < e; ++m) kept = std::min(kept, idx[m]);
      for (size_t m = k; m < e; ++m)
        if (idx[m] != kept) dups.push_back({idx[m], kept});
      auto v = dt.nearest_vertex(P2(pts[kept].x, pts[kept].y));
      v->info() = kept;
    }
    k = e;
  }
  std::sort(dups.begin(), dups.end());
  return dups;
}

// Fewer than 3 distinct points or all collinear (the triangulation has
// dimension < 2): see the header.
void compute_degenerate(const std::vector<Point>& pts, double r2, Result& res) {
  std::vector<int> idx = lex_order(pts);
  std::vector<char> dropped(pts.size(), 0);
  for (const auto& d : res.duplicates) dropped[d[0]] = 1;
  std::vector<int> line;
  for (int i : idx)
    if (!dropped[i]) line.push_back(i);
  std::vector<char> used(pts.size(), 0);
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const int a = line[k], b = line[k + 1];
    if (dist2(pts[a], pts[b]) <= 4.0 * r2) {
      std::array<int, 2> s = {std::min(a, b), std::max(a, b)};
      res.boundary.push_back(s);
      res.singular_edges.push_back(s);
      used[a] = used[b] = 1;
    }
  }
  for (int i : line)
    if (!used[i]) res.isolated.push_back(i);
  std::sort(res.isolated.begin(), res.isolated.end());
}

}  // namespace

double smallest_distance(const std::vector<Point>& pts) {
  check_finite(pts);
  DT dt;
  build(dt, pts);
  if (dt.number_of_vertices() < 2)
    throw std::invalid_argument("alpha_shape::smallest_distance: fewer than two distinct particles");
  double best = std::numeric_limits<double>::infinity();
  if (dt.dimension() < 2) {  // collinear: the nearest pair is consecutive along the line
    std::vector<int> idx = lex_order(pts);
    for (size_t k = 0; k + 1 < idx.size(); ++k) {
      const double d = dist2(pts[idx[k]], pts[idx[k + 1]]);
      if (d > 0) best = std::min(best, d);
    }
    return std::sqrt(best);
  }
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const P2& p = e->first->vertex(DT::ccw(e->second))->point();
    const P2& q = e->first->vertex(DT::cw(e->second))->point();
    best = std::min(best, CGAL::to_double(CGAL::squared_distance(p, q)));
  }
  return std::sqrt(best);
}

Result compute(const std::vector<Point>& pts, double alpha, double H) {
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw std::invalid_argument("alpha_shape::compute: alpha must be a positive number");
  if (!(H > 0) || !std::isfinite(H))
    throw std::invalid_argument("alpha_shape::compute: H must be a positive number");
  check_finite(pts);
  const double r = alpha * H, r2 = r * r;
  Result res;
  if (pts.empty()) return res;

  DT dt;
  build(dt, pts);
  res.duplicates = duplicates_of(dt, pts);
  if (dt.dimension() < 2) {
    compute_degenerate(pts, r2, res);
    return res;
  }

  // Squared circumradius of every face (infinite faces: +inf).
  const double inf = std::numeric_limits<double>::infinity();
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) {
    if (dt.is_infinite(f)) {
      f->info() = inf;
    } else {
      const double R2 = CGAL::to_double(
          CGAL::squared_radius(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
      f->info() = R2 < inf ? R2 : inf;  // a face too flat for doubles (inf or NaN) is exterior
    }
  }

  std::vector<char> used(pts.size(), 0);
  res.triangles.reserve(2 * dt.number_of_vertices());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    if (f->info() < r2) {  // interior face: circumradius < r
      const int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
      res.triangles.push_back({a, b, c});  // CGAL faces are CCW
      used[a] = used[b] = used[c] = 1;
    }
  }

  // Edges.  r_min <= r <= max(R1, R2) with r_min = |ab|/2 (Gabriel) or
  // min(R1, R2).  An edge between an interior and an exterior face satisfies it
  // by construction (|ab|/2 <= R1 < r <= R2), so it is decided from the faces
  // alone — the regular boundary then closes in loops whatever the rounding.
  // Only an edge between two exterior faces (r <= min(R1, R2)) needs r_min.
  std::vector<std::array<int, 2>> regular;
  const K::Side_of_bounded_circle_2 side = K().side_of_bounded_circle_2_object();
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const DT::Face_handle f = e->first;
    const int i = e->second;
    const DT::Face_handle g = f->neighbor(i);
    const bool f_in = f->info() < r2, g_in = g->info() < r2;
    if (f_in && g_in) continue;
    const DT::Vertex_handle va = f->vertex(DT::ccw(i)), vb = f->vertex(DT::cw(i));
    const int a = va->info(), b = vb->info();
    if (f_in || g_in) {  // f lies left of a->b, g left of b->a
      const std::array<int, 2> s = f_in ? std::array<int, 2>{a, b} : std::array<int, 2>{b, a};
      res.boundary.push_back(s);
      regular.push_back(s);
      used[a] = used[b] = 1;
      continue;
    }
    const P2 &pa = va->point(), &pb = vb->point();
    // Gabriel: neither opposite vertex strictly inside the diametral circle.
    bool gabriel = true;
    if (!dt.is_infinite(f->vertex(i)))
      gabriel = side(pa, pb, f->vertex(i)->point()) != CGAL::ON_BOUNDED_SIDE;
    const DT::Vertex_handle vg = g->vertex(g->index(f));
    if (gabriel && !dt.is_infinite(vg)) gabriel = side(pa, pb, vg->point()) != CGAL::ON_BOUNDED_SIDE;
    const double rmin2 =
        gabriel ? 0.25 * CGAL::to_double(CGAL::squared_distance(pa, pb)) : std::min(f->info(), g->info());
    if (r2 < rmin2) continue;
    const std::array<int, 2> s = {std::min(a, b), std::max(a, b)};  // singular: no body on either side
    res.boundary.push_back(s);
    res.singular_edges.push_back(s);
    used[a] = used[b] = 1;
  }

  // CGAL reports an edge from the face at the lower address: the order above
  // depends on the heap.  Sorted, the output depends on the particles alone.
  const auto by_particles = [](const std::array<int, 2>& s, const std::array<int, 2>& t) {
    const std::array<int, 3> ks = {std::min(s[0], s[1]), std::max(s[0], s[1]), s[0]};
    const std::array<int, 3> kt = {std::min(t[0], t[1]), std::max(t[0], t[1]), t[0]};
    return ks < kt;
  };
  std::sort(res.boundary.begin(), res.boundary.end(), by_particles);
  std::sort(regular.begin(), regular.end(), by_particles);
  std::sort(res.singular_edges.begin(), res.singular_edges.end());

  std::vector<char> dropped(pts.size(), 0);
  for (const auto& d : res.duplicates) dropped[d[0]] = 1;
  for (size_t i = 0; i < pts.size(); ++i)
    if (!used[i] && !dropped[i]) res.isolated.push_back((int)i);
  res.loops = trace_loops(pts, regular);
  return res;
}

}  // namespace alpha_shape
