// alpha_shape/ — boundary of a particle cloud by the alpha shape (paper, eqs. 5-9).
//
// Contract.  Particles in, classification out; nothing else.  A segment (i, j)
// is a boundary segment when an empty circle of radius r = alpha*H passes
// through particles i and j ("empty": no other particle strictly inside).
// H is the smallest particle distance of the *undeformed* set, supplied by the
// caller (stored with the particles, never recomputed from the deformed cloud:
// that would change the critical stretch lambda_c = 2 alpha, eq. 8).
//
// Production path (compute): CGAL Delaunay triangulation, then one O(N) pass at
// the fixed r.  The empty circles through a Delaunay edge have their centres on
// its Voronoi edge, so their radii fill [r_min, max(R1, R2)] with R1, R2 the
// circumradii of the two adjacent faces (infinite outside the hull) and r_min
// half the edge length if the edge is Gabriel (diametral circle empty), else
// min(R1, R2).  Hence: face interior  <=>  circumradius < r;  edge boundary
// <=>  r_min <= r <= max(R1, R2).  Every edge between an interior and an
// exterior face is a boundary segment, so the regular boundary closes in loops.
//
// Degenerate input (documented behaviour, no exception):
//  * fewer than 3 points or all points collinear: no faces; consecutive points
//    along the line closer than 2r are singular segments (on a line a circle
//    through i, j contains only points between i and j), all others isolated;
//  * duplicate points (identical coordinates): only the first index of each
//    group is used; the others are listed in Result::duplicates and appear in
//    no other list — the caller decides what to do with them.
// Bad input (non-finite coordinates, alpha <= 0, H <= 0) throws
// std::invalid_argument.
#pragma once
#include <array>
#include <vector>

namespace alpha_shape {

struct Point { double x, y; };

struct Result {
  std::vector<std::array<int, 3>> triangles;      // interior faces (circumradius < r), CCW
  std::vector<std::array<int, 2>> boundary;       // all boundary segments (regular and singular);
                                                  // regular ones oriented with the body on the left,
                                                  // singular ones with the smaller index first;
                                                  // sorted by (smaller, larger index)
  std::vector<std::vector<int>> loops;            // closed loops of the regular segments (outer CCW,
                                                  // holes CW); loop {a,b,c} means a->b->c->a.  A particle
                                                  // where two loops touch (pinch) appears in both.
  std::vector<std::array<int, 2>> singular_edges; // boundary segments bounding no interior face (sorted)
  std::vector<int> isolated;                      // particles on no boundary segment and no face
  std::vector<std::array<int, 2>> duplicates;     // (dropped i, kept j): particle i coincides with j
};

// Smallest distance between two particles at distinct positions (the H of the
// paper); coincident particles are ignored.  O(N log N) via the Delaunay
// triangulation (the nearest pair is a Delaunay edge).  Throws
// std::invalid_argument when there are fewer than two distinct positions.
double smallest_distance(const std::vector<Point>& pts);

// Production path: Delaunay triangulation + one O(N) pass at fixed r = alpha*H.
Result compute(const std::vector<Point>& pts, double alpha, double H);

// Closed loops from regular boundary segments oriented with the body on the
// left (used by compute; exposed for tests and for callers that filter
// segments).  At a pinch particle the walk turns to the first outgoing segment
// clockwise from the incoming one, which keeps the body on the left.
// Throws std::invalid_argument if the segments do not close.
std::vector<std::vector<int>> trace_loops(const std::vector<Point>& pts,
                                          const std::vector<std::array<int, 2>>& regular);

// `pfem alpha-shape --alpha A [--H H] POINTS`: reads `x y` per line (`#` starts
// a comment), prints `i j` per boundary segment (0-based; the regular ones loop
// by loop in walking order with the body on the left, then the singular ones)
// on stdout and a one-line summary on stderr; errors name FILE:LINE.  Returns
// the process exit code.
int cli_main(int argc, char** argv);

}  // namespace alpha_shape
