#include "deck/fe/girder_beam.hpp"

namespace bridgemc::internal {

namespace {
constexpr int kW = 0, kBx = 1, kBy = 2, kU = 3, kV = 4, kPer = 5;
}  // namespace

void GirderMatrices(double L, const GirderSection& s, BeamMatrix* K, BeamMatrix* M) {
  K->setZero();
  M->setZero();
  const double e = s.offset, dN[2] = {-1 / L, 1 / L};
  using Row = Eigen::Matrix<double, 1, 10>;
  Row axial = Row::Zero(), bend = Row::Zero(), shear = Row::Zero(), twist = Row::Zero();
  for (int a = 0; a < 2; ++a) {
    axial(kPer * a + kU) = dN[a];
    axial(kPer * a + kBx) = e * dN[a];
    bend(kPer * a + kBx) = dN[a];
    shear(kPer * a + kW) = dN[a];
    shear(kPer * a + kBx) = -0.5;  // N_a at the element's middle
    twist(kPer * a + kBy) = dN[a];
  }
  *K = L * (s.E * s.area * axial.transpose() * axial + s.E * s.inertia * bend.transpose() * bend +
            s.G * s.shear_area * shear.transpose() * shear +
            s.G * s.torsion * twist.transpose() * twist);
  // Consistent mass: int N_a N_b dx = L / 6 (2 on the diagonal, 1 off it), for each of the
  // displacements the kinetic energy holds (u_c = u + e bx, v_c = v + e by).
  const double m = s.density * s.area;
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const double nn = L / 6 * (a == b ? 2 : 1);
      Row ua = Row::Zero(), ub = Row::Zero(), va = Row::Zero(), vb = Row::Zero();
      ua(kPer * a + kU) = 1, ua(kPer * a + kBx) = e;
      ub(kPer * b + kU) = 1, ub(kPer * b + kBx) = e;
      va(kPer * a + kV) = 1, va(kPer * a + kBy) = e;
      vb(kPer * b + kV) = 1, vb(kPer * b + kBy) = e;
      *M += m * nn * (ua.transpose() * ub + va.transpose() * vb);
      (*M)(kPer * a + kW, kPer * b + kW) += m * nn;
      (*M)(kPer * a + kBx, kPer * b + kBx) += s.density * s.inertia * nn;
      (*M)(kPer * a + kBy, kPer * b + kBy) += s.density * s.polar * nn;
    }
  }
}

}  // namespace bridgemc::internal
