/* ----------------------------------------------------------------------
   Registration of the seawall fix styles with a LAMMPS host (plugin load
   or auto-loading from LAMMPS_PLUGIN_PATH). Registration only.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "fix_sph_guard.h"
#include "fix_sph_integrate.h"
#include "fix_sph_wall_pressure.h"
#include "fix_wall_sph_lj.h"
#include "fix_wave_damping.h"
#include "fix_wave_paddle.h"
#include "pair_sph_taitwater_cubic.h"
#include "pair_sph_wcsph.h"

using namespace LAMMPS_NS;

#ifndef SEAWALL_LAMMPS_VERSION
#define SEAWALL_LAMMPS_VERSION "22 Jul 2025"
#endif

static void *wave_paddle_creator(void *lmp, int argc, char **argv)
{
  return new FixWavePaddle(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *wave_damping_creator(void *lmp, int argc, char **argv)
{
  return new FixWaveDamping(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *wall_sph_lj_creator(void *lmp, int argc, char **argv)
{
  return new FixWallSPHLJ(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *sph_wall_pressure_creator(void *lmp, int argc, char **argv)
{
  return new FixSPHWallPressure(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *sph_taitwater_cubic_creator(void *lmp)
{
  return new PairSPHTaitwaterCubic(static_cast<LAMMPS *>(lmp));
}

static void *sph_wcsph_creator(void *lmp)
{
  return new PairSPHWCSPH(static_cast<LAMMPS *>(lmp));
}

static void *sph_guard_creator(void *lmp, int argc, char **argv)
{
  return new FixSPHGuard(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *sph_integrate_creator(void *lmp, int argc, char **argv)
{
  return new FixSPHIntegrate(static_cast<LAMMPS *>(lmp), argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  lammpsplugin_t plugin;

  plugin.version = SEAWALL_LAMMPS_VERSION;
  plugin.style = "fix";
  plugin.name = "wave/paddle";
  plugin.info = "seawall: piston wavemaker, damped sinusoid (Viccione et al. eq. 6)";
  plugin.author = "seawall developers";
  plugin.creator.v2 = &wave_paddle_creator;
  plugin.handle = handle;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "wave/damping";
  plugin.info = "seawall: passive wave-damping zone, -m rate s^2 v rising over the zone";
  plugin.creator.v2 = &wave_damping_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "wall/sph/lj";
  plugin.info = "seawall: Lennard-Jones-like repulsive boundary particles (eq. 5, Monaghan 1994)";
  plugin.creator.v2 = &wall_sph_lj_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "sph/wall/pressure";
  plugin.info = "seawall: Adami et al. (2012) wall pressure for boundary particles in the SPH sums";
  plugin.creator.v2 = &sph_wall_pressure_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "sph/guard";
  plugin.info = "seawall: stop a run on NaN, lost atoms, penetration, density or speed bounds";
  plugin.creator.v2 = &sph_guard_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "sph/integrate";
  plugin.info = "seawall: WCSPH time integration with x, vest and rho consistent at the force "
                "call (pc, symplectic, verlet)";
  plugin.creator.v2 = &sph_integrate_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "pair";
  plugin.name = "sph/taitwater/cubic";
  plugin.info = "seawall: WCSPH Tait water (pair sph/taitwater physics) with the cubic spline kernel (eq. 2)";
  plugin.creator.v1 = &sph_taitwater_cubic_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "sph/wcsph";
  plugin.info = "seawall: WCSPH Tait water, Lucy/cubic/Wendland kernels, density diffusion "
                "(Molteni & Colagrossi 2009, Fourtakas et al. 2019)";
  plugin.creator.v1 = &sph_wcsph_creator;
  (*register_plugin)(&plugin, lmp);
}
