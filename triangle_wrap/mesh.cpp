// triangle_wrap/mesh.cpp — the PFEM uses of the mesher: particles inside the
// alpha boundary without new points, refinement with linear transfer of nodal
// values to inserted points (no CGAL here).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "triangle_wrap/triangle_wrap.hpp"

namespace triangle_wrap {

std::vector<Seg> regular_segments(const alpha_shape::Result& shape) {
  std::set<Seg> singular(shape.singular_edges.begin(), shape.singular_edges.end());
  std::vector<Seg> out;
  out.reserve(shape.boundary.size());
  for (const auto& s : shape.boundary)
    if (!singular.count(s)) out.push_back(s);
  return out;
}

namespace {
triangulateio input_of(const std::vector<Point>& pts, const std::vector<Seg>& segments) {
  triangulateio in;
  in.pointlist.reserve(2 * pts.size());
  for (const auto& p : pts) in.pointlist.push_back(p.x), in.pointlist.push_back(p.y);
  in.segmentlist.reserve(2 * segments.size());
  for (const auto& s : segments) in.segmentlist.push_back(s[0]), in.segmentlist.push_back(s[1]);
  return in;
}
std::vector<Tri> triangles_of(const triangulateio& out) {
  std::vector<Tri> t(out.numberoftriangles());
  for (size_t k = 0; k < t.size(); ++k)
    t[k] = {out.trianglelist[3 * k], out.trianglelist[3 * k + 1], out.trianglelist[3 * k + 2]};
  return t;
}
}  // namespace

std::vector<Tri> mesh_particles(const std::vector<Point>& pts, const std::vector<Seg>& segments) {
  triangulateio out;
  triangulate("pzQ", input_of(pts, segments), out);
  if (out.numberofpoints() != (int)pts.size())
    throw std::runtime_error("triangle_wrap::mesh_particles: boundary segments cross each other");
  return triangles_of(out);
}

std::vector<Tri> mesh_particles(const alpha_shape::Result& shape) { return shape.triangles; }

std::vector<double> interpolate_linear(const std::vector<Point>& P, const std::vector<Tri>& T,
                                       const std::vector<double>& values, int ncomp,
                                       const std::vector<Point>& Q) {
  if (ncomp < 1 || values.size() != P.size() * (size_t)ncomp)
    throw std::invalid_argument("triangle_wrap::interpolate_linear: values must hold ncomp per old point");
  if (T.empty() && !Q.empty()) throw std::invalid_argument("triangle_wrap::interpolate_linear: no old triangles");
  for (const auto& t : T)
    for (int v : t)
      if (v < 0 || (size_t)v >= P.size())
        throw std::invalid_argument("triangle_wrap::interpolate_linear: triangle names a missing point");
  std::vector<double> out(Q.size() * ncomp, 0.0);
  if (Q.empty()) return out;

  // Uniform grid of triangle bounding boxes, about one triangle per cell.
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& t : T)
    for (int v : t) x0 = std::min(x0, P[v].x), x1 = std::max(x1, P[v].x), y0 = std::min(y0, P[v].y), y1 = std::max(y1, P[v].y);
  const double w = std::max(x1 - x0, 1e-300), h = std::max(y1 - y0, 1e-300);
  const int g = std::max(1, (int)std::sqrt((double)T.size()));
  const int gx = std::max(1, std::min(4 * g, (int)std::ceil(g * std::sqrt(w / h)))),
            gy = std::max(1, std::min(4 * g, (int)std::ceil(g * std::sqrt(h / w))));
  auto cx = [&](double x) { return std::clamp((int)((x - x0) / w * gx), 0, gx - 1); };
  auto cy = [&](double y) { return std::clamp((int)((y - y0) / h * gy), 0, gy - 1); };
  std::vector<int> start((size_t)gx * gy + 1, 0), items;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill(start.begin(), start.end() - 1);
    if (pass == 1) items.resize(start.back());
    for (size_t k = 0; k < T.size(); ++k) {
      const Point &a = P[T[k][0]], &b = P[T[k][1]], &c = P[T[k][2]];
      const int i0 = cx(std::min({a.x, b.x, c.x})), i1 = cx(std::max({a.x, b.x, c.x}));
      const int j0 = cy(std::min({a.y, b.y, c.y})), j1 = cy(std::max({a.y, b.y, c.y}));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const size_t cell = (size_t)j * gx + i;
          if (pass == 0) ++start[cell + 1];
          else items[fill[cell]++] = (int)k;
        }
    }
    if (pass == 0)
      for (size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  }

  // Barycentric coordinates of q in triangle k, and their smallest one.
  auto bary = [&](size_t k, const Point& q, double l[3]) {
    const Point &a = P[T[k][0]], &b = P[T[k][1]], &c = P[T[k][2]];
    const double det = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    l[1] = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / det;
    l[2] = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / det;
    l[0] = 1 - l[1] - l[2];
    return std::min({l[0], l[1], l[2]});
  };
  // Closest point of triangle k to q, as barycentric coordinates.
  auto closest = [&](size_t k, const Point& q, double l[3]) {
    double best = INFINITY;
    for (int e = 0; e < 3; ++e) {
      const Point &a = P[T[k][e]], &b = P[T[k][(e + 1) % 3]];
      const double dx = b.x - a.x, dy = b.y - a.y, L = dx * dx + dy * dy;
      const double t = L > 0 ? std::clamp(((q.x - a.x) * dx + (q.y - a.y) * dy) / L, 0.0, 1.0) : 0.0;
      const double ex = a.x + t * dx - q.x, ey = a.y + t * dy - q.y, d = ex * ex + ey * ey;
      if (d < best) {
        best = d;
        l[e] = 1 - t, l[(e + 1) % 3] = t, l[(e + 2) % 3] = 0;
      }
    }
    return best;
  };

  for (size_t m = 0; m < Q.size(); ++m) {
    double l[3] = {1, 0, 0}, best_l[3] = {1, 0, 0}, best_min = -INFINITY;
    size_t best_k = 0;
    const size_t cell = (size_t)cy(Q[m].y) * gx + cx(Q[m].x);
    for (int s = start[cell]; s < start[cell + 1] && best_min < 0; ++s) {
      const double mn = bary(items[s], Q[m], l);
      if (mn > best_min) best_min = mn, best_k = items[s], std::copy(l, l + 3, best_l);
    }
    if (best_min < -1e-12) {  // outside every old triangle: nearest point of the nearest triangle
      double best_d = INFINITY;
      for (size_t k = 0; k < T.size(); ++k) {
        const double d = closest(k, Q[m], l);
        if (d < best_d) best_d = d, best_k = k, std::copy(l, l + 3, best_l);
      }
    }
    for (int c = 0; c < ncomp; ++c) {
      double v = 0;
      for (int r = 0; r < 3; ++r) v += best_l[r] * values[(size_t)T[best_k][r] * ncomp + c];
      out[m * ncomp + c] = v;
    }
  }
  return out;
}

Refined refine_particles(const std::vector<Point>& pts, const std::vector<Seg>& segments,
                         const std::string& quality_switches, const std::vector<Tri>& old_tris,
                         const std::vector<double>& values, int ncomp) {
  for (char c : quality_switches)
    if (c == 'z' || c == 'p' || c == 'Q' || c == 'e' || c == 'n')
      throw std::invalid_argument("triangle_wrap::refine_particles: pass only q, a and Y switches");
  if (ncomp < 1 || values.size() != pts.size() * (size_t)ncomp)
    throw std::invalid_argument("triangle_wrap::refine_particles: values must hold ncomp per particle");
  triangulateio out;
  triangulate("pzQ" + quality_switches, input_of(pts, segments), out);
  Refined r;
  const int n = (int)pts.size(), ntot = out.numberofpoints();
  r.points.resize(ntot);
  for (int i = 0; i < ntot; ++i) r.points[i] = {out.pointlist[2 * i], out.pointlist[2 * i + 1]};
  r.point_markers = out.pointmarkerlist;
  r.triangles = triangles_of(out);
  r.values = values;
  const std::vector<Point> inserted(r.points.begin() + n, r.points.end());
  const std::vector<double> iv = interpolate_linear(pts, old_tris, values, ncomp, inserted);
  r.values.insert(r.values.end(), iv.begin(), iv.end());
  return r;
}

}  // namespace triangle_wrap
