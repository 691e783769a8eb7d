/* -*- c++ -*- ----------------------------------------------------------
   pair sph/taitwater/cubic: WCSPH with the Tait EOS and Monaghan viscosity,
   the physics of pair sph/taitwater with the paper's cubic spline kernel (2)
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/taitwater/cubic,PairSPHTaitwaterCubic);
// clang-format on
#else

#ifndef SEAWALL_PAIR_SPH_TAITWATER_CUBIC_H
#define SEAWALL_PAIR_SPH_TAITWATER_CUBIC_H

#include "pair.h"

namespace LAMMPS_NS {

class PairSPHTaitwaterCubic : public Pair {
 public:
  PairSPHTaitwaterCubic(class LAMMPS *);
  ~PairSPHTaitwaterCubic() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  double init_one(int, int) override;

  // dW/dr divided by r for support radius `support` (= 2h) in `dim` dimensions [1/length^(dim+2)]
  static double kernel_gradient_over_r(double r, double support, int dim);
  static double kernel(double r, double support, int dim);

 protected:
  double *rho0, *soundspeed, *B;
  double **cut, **viscosity;
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
