// elmt/t3.cpp — the plane-strain T3 element of the paper (eqs. 13-16, 24) and
// its history transfer (eqs. 14, 15, 26-30), on the C ABI of pfem_elmt.h.
//
// Updated Lagrangian on the particle positions: X = xl are the positions at the
// start of the PFEM step, x = xl + ul the current ones.  With the linear shape
// functions of eq. (13) the gradients are constant, so one Gauss point at
// r = s = 1/3 integrates the element exactly for a constant stress.
#include "elmt/pfem_elmt.h"

#include <Eigen/Core>
#include <Eigen/LU>  // fixed-size determinant
#include <cmath>

namespace {

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Gradients of N_1..N_3 (eq. 13) with respect to the coordinates of the
// triangle with corners c[0..2]: rows are dN_a/dx_i.  Returns the signed area.
double shape_gradients(const Vec2 c[3], Mat32& dN) {
  Mat2 J;  // J_ij = dx_i / dr_j with r_1 = r, r_2 = s
  J.col(0) = c[1] - c[0];
  J.col(1) = c[2] - c[0];
  const double det = J.determinant();
  const double area = 0.5 * det;
  if (!(area > 0.0) || !std::isfinite(area)) return area;
  // dN_a/dx = dN_a/dr J^{-1}, dN/dr = [-1 -1; 1 0; 0 1] (eq. 13)
  Mat2 Ji;
  Ji << J(1, 1), -J(0, 1), -J(1, 0), J(0, 0);
  Ji /= det;
  dN.row(1) = Ji.row(0);
  dN.row(2) = Ji.row(1);
  dN.row(0) = -Ji.row(0) - Ji.row(1);
  return area;
}

// History record <-> tensors (pfem_elmt.h: [F11 F12 F21 F22 F33 | Fp.. | psi]).
Mat3 record_tensor(const double* r) {
  Mat3 A = Mat3::Zero();
  A(0, 0) = r[0];
  A(0, 1) = r[1];
  A(1, 0) = r[2];
  A(1, 1) = r[3];
  A(2, 2) = r[4];
  return A;
}

void tensor_record(const Mat3& A, double* r) {
  r[0] = A(0, 0);
  r[1] = A(0, 1);
  r[2] = A(1, 0);
  r[3] = A(1, 1);
  r[4] = A(2, 2);
}

int fail(int code, const double gp_n[PFEM_NHIST], double gp[PFEM_NHIST], double s[36],
         double p[6], double sig[4]) {
  for (int i = 0; i < PFEM_NHIST; ++i) gp[i] = gp_n[i];
  if (s)
    for (int i = 0; i < 36; ++i) s[i] = 0.0;
  for (int i = 0; i < 6; ++i) p[i] = 0.0;
  if (sig)
    for (int i = 0; i < 4; ++i) sig[i] = 0.0;
  return code;
}

}  // namespace

extern "C" {

// Eq. (14), (15): values at the Gauss point r = s = 1/3, where N_I = 1/3.
void pfem_t3_gp_history(const double nodal[3 * PFEM_NHIST], double gp[PFEM_NHIST]) {
  for (int c = 0; c < PFEM_NHIST; ++c)
    gp[c] = (nodal[c] + nodal[c + PFEM_NHIST] + nodal[c + 2 * PFEM_NHIST]) / 3.0;
}

int pfem_t3_j2(const pfem_j2_params* mp, const double xl[6], const double ul[6],
               const double gp_n[PFEM_NHIST], double gp[PFEM_NHIST], double s[36],
               double p[6], double sig[4]) {
  Vec2 X[3], u[3], x[3];
  for (int a = 0; a < 3; ++a) {
    X[a] = Vec2(xl[2 * a], xl[2 * a + 1]);
    u[a] = Vec2(ul[2 * a], ul[2 * a + 1]);
    x[a] = X[a] + u[a];
  }

  // F_act = dx/dX = 1 + sum_a u_a (x) dN_a/dX, constant on the element (the
  // displacement form keeps F_act = 1 exact for u = 0 and small strains accurate).
  Mat32 dNdX, dNdx;
  const double A0 = shape_gradients(X, dNdX);
  if (!(A0 > 0.0) || !std::isfinite(A0)) return fail(PFEM_EINVERTED, gp_n, gp, s, p, sig);
  const double a = shape_gradients(x, dNdx);  // current area: dv of eq. (24)
  if (!(a > 0.0) || !std::isfinite(a)) return fail(PFEM_EINVERTED, gp_n, gp, s, p, sig);

  Mat2 Fact = Mat2::Identity();
  for (int b = 0; b < 3; ++b) Fact.noalias() += u[b] * dNdX.row(b);

  // Eq. (16): F = F_act F_old; the 33 component of F_act is 1 (plane strain).
  const Mat3 Fold = record_tensor(gp_n);
  Mat3 Fa = Mat3::Identity();
  Fa.topLeftCorner<2, 2>() = Fact;
  const Mat3 F = Fa * Fold;
  const Mat3 Fpn = record_tensor(gp_n + 5);

  Mat3 tau, Fp;
  Mat4 am;
  double psi = 0.0;
  const int err = pfem_j2_update(mp, F.data(), Fpn.data(), gp_n[10], tau.data(), Fp.data(),
                                 &psi, s ? am.data() : nullptr);
  if (err) return fail(err, gp_n, gp, s, p, sig);

  // Cauchy stress sigma = tau / J, J = det F of the 3x3 F (F33 = F_old,33 = 1).
  const double J = F.determinant();
  const Mat3 sg = tau / J;
  const Mat2 s2 = sg.topLeftCorner<2, 2>();

  // Eq. (24), residual: r_a = int B_a^T sigma dv = a sigma dN_a/dx; p = -r.
  for (int b = 0; b < 3; ++b) {
    const Vec2 r = a * (s2 * dNdx.row(b).transpose());
    p[2 * b] = -r(0);
    p[2 * b + 1] = -r(1);
  }

  // Eq. (24), tangent: K_(ai)(bk) = a dN_a/dx_j a_ijkl dN_b/dx_l.  With
  // a_ijkl = c_ijkl + sigma_jl delta_ik (pfem_elmt.h) this is the B^T C B term
  // plus the geometric stiffness g_IJ 1, g_IJ = dN_I/dx . sigma dN_J/dx.
  // am is 4x4 over the pairs ij ordered 11,21,12,22: index i + 2 j.
  if (s) {
    // M_a(i, kl) = dN_a/dx_j a_(ij)(kl), then K_(ai)(bk) = M_a(i, k+2l) dN_b/dx_l.
    Eigen::Matrix<double, 2, 4> M[3];
    for (int ia = 0; ia < 3; ++ia)
      for (int i = 0; i < 2; ++i)
        M[ia].row(i) = a * (dNdx(ia, 0) * am.row(i) + dNdx(ia, 1) * am.row(i + 2));
    Eigen::Map<Mat6> K(s);
    for (int ib = 0; ib < 3; ++ib)
      for (int k = 0; k < 2; ++k) {
        const double b0 = dNdx(ib, 0), b1 = dNdx(ib, 1);
        for (int ia = 0; ia < 3; ++ia)
          for (int i = 0; i < 2; ++i)
            K(2 * ia + i, 2 * ib + k) = M[ia](i, k) * b0 + M[ia](i, k + 2) * b1;
      }
  }

  if (sig) {
    sig[0] = sg(0, 0);
    sig[1] = sg(1, 1);
    sig[2] = sg(2, 2);
    sig[3] = sg(0, 1);
  }
  tensor_record(F, gp);
  tensor_record(Fp, gp + 5);
  gp[10] = psi;
  return 0;
}

int pfem_t3_j2_feap(const pfem_j2_params* mp, const double xe[6], const double ue[6], const double* h1,
                    const double* h3, double* h2, double ctan1, int want_s, int ndf, int nst, double* s,
                    double* p) {
  double gpn[PFEM_NHIST], gp[PFEM_NHIST], se[36], pe[6];
  for (int i = 0; i < 5; ++i) gpn[i] = h3[i];
  for (int i = 0; i < 6; ++i) gpn[5 + i] = h1[i];
  const int err = pfem_t3_j2(mp, xe, ue, gpn, gp, want_s ? se : nullptr, pe, nullptr);
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 2; ++i) p[ndf * a + i] += pe[2 * a + i];
  if (want_s)
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 2; ++k)
        for (int a = 0; a < 3; ++a)
          for (int i = 0; i < 2; ++i)
            s[(ndf * a + i) + (size_t)nst * (ndf * b + k)] += ctan1 * se[(2 * a + i) + 6 * (2 * b + k)];
  for (int i = 0; i < 6; ++i) h2[i] = gp[5 + i];
  return err;
}

int pfem_t3_j2_project_feap(const pfem_j2_params* mp, const double xe[6], const double ue[6], const double* h1,
                            const double* h3, int nen, double* w, double* P) {
  double gpn[PFEM_NHIST], gp[PFEM_NHIST], pe[6], sg[4], q[PFEM_NPROJ], wl[3], pq[3 * PFEM_NPROJ];
  for (int i = 0; i < 5; ++i) gpn[i] = h3[i];
  for (int i = 0; i < 6; ++i) gpn[5 + i] = h1[i];
  const int err = pfem_t3_j2(mp, xe, ue, gpn, gp, nullptr, pe, sg);
  for (int i = 0; i < PFEM_NHIST; ++i) q[i] = gp[i];
  for (int i = 0; i < 4; ++i) q[PFEM_NHIST + i] = sg[i];
  double fp2 = 0;
  for (int i = 5; i < 10; ++i) fp2 += gp[i] * gp[i];
  q[15] = std::sqrt(fp2);  // |Fp| (Frobenius)
  q[16] = std::sqrt(0.5 * ((sg[0] - sg[1]) * (sg[0] - sg[1]) + (sg[1] - sg[2]) * (sg[1] - sg[2]) +
                           (sg[2] - sg[0]) * (sg[2] - sg[0])) +
                    3.0 * sg[3] * sg[3]);  // von Mises
  pfem_t3_project(xe, ue, PFEM_NPROJ, q, wl, pq);
  for (int a = 0; a < 3; ++a) {
    w[a] += wl[a];
    for (int c = 0; c < PFEM_NPROJ; ++c) P[a + (size_t)nen * c] += pq[c + PFEM_NPROJ * a];
  }
  return err;
}

// Eqs. (28), (30) with the one-point rule: int N_a f dv = f a / 3 for the
// Gauss-point value f.  Degenerate or inverted elements contribute nothing.
void pfem_t3_project(const double xl[6], const double ul[6], int nq, const double q[],
                     double w[3], double P[]) {
  Vec2 x[3];
  for (int a = 0; a < 3; ++a) x[a] = Vec2(xl[2 * a] + ul[2 * a], xl[2 * a + 1] + ul[2 * a + 1]);
  double area = 0.5 * ((x[1] - x[0])(0) * (x[2] - x[0])(1) - (x[1] - x[0])(1) * (x[2] - x[0])(0));
  if (!(area > 0.0) || !std::isfinite(area)) area = 0.0;
  const double wa = area / 3.0;
  for (int a = 0; a < 3; ++a) {
    w[a] = wa;
    for (int c = 0; c < nq; ++c) P[c + nq * a] = wa * q[c];
  }
}

}  // extern "C"
