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

#include "pair_sph_wcsph.h"

namespace LAMMPS_NS {

// pair sph/wcsph with kernel cubic and no density diffusion, under the paper's style name and
// syntax (no settings, six-value coefficients): its loops, so the paper scheme runs as fast
class PairSPHTaitwaterCubic : public PairSPHWCSPH {
 public:
  PairSPHTaitwaterCubic(class LAMMPS *);
  void settings(int, char **) override;
  void coeff(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
