/* ----------------------------------------------------------------------
   pair sph/taitwater/cubic

   Weakly compressible SPH of Viccione et al.: continuity (3a), momentum with
   Monaghan's artificial viscosity (3b), Tait EOS (4) with gamma = 7 and
   B = c0^2 rho0 / 7, exactly as LAMMPS' pair sph/taitwater computes them,
   but with the cubic spline kernel (2) of Monaghan & Lattanzio (1985) in
   place of the Lucy kernel. The pair cutoff is the kernel support 2h:

     W(q) = s / h^d * { 1 - 3/2 q^2 + 3/4 q^3   0 <= q < 1
                      { 1/4 (2 - q)^3           1 <= q < 2,    q = r / h
     s = 10 / (7 pi) in 2D, 1 / pi in 3D.

   (The paper prints the same polynomial as 2/3 - q^2 + q^3/2 with q = r/2h,
   which contradicts its own support 2h; q = r/h is the consistent reading.)
   Velocities are read from vest, as in sph/taitwater, so moving boundaries
   and the velocity-Verlet predictor of fix sph behave identically.

   This is pair sph/wcsph kernel cubic (no density diffusion, no ddt
   keyword): the same expressions, and its blocked loop.
------------------------------------------------------------------------- */

#include "pair_sph_taitwater_cubic.h"

#include "error.h"

using namespace LAMMPS_NS;

PairSPHTaitwaterCubic::PairSPHTaitwaterCubic(LAMMPS *lmp) :
    PairSPHWCSPH(lmp, "sph/taitwater/cubic")
{
  kernel_kind = CUBIC;
}

void PairSPHTaitwaterCubic::settings(int narg, char **arg)
{
  if (narg != 0)
    error->all(FLERR, "Pair style sph/taitwater/cubic takes no settings; got {}", arg[0]);
  PairSPHWCSPH::settings(0, arg);
  kernel_kind = CUBIC;
}

void PairSPHTaitwaterCubic::coeff(int narg, char **arg)
{
  if (narg != 6)
    error->all(FLERR,
               "Pair sph/taitwater/cubic coefficients: I J rho0 [mass/volume] c0 [velocity] "
               "alpha [-] support [length]; got {} values",
               narg);
  PairSPHWCSPH::coeff(narg, arg);
}
