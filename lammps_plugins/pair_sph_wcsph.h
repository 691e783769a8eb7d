/* -*- c++ -*- ----------------------------------------------------------
   pair sph/wcsph: weakly compressible SPH (Tait EOS, Monaghan viscosity)
   with a choice of kernel (Lucy, cubic spline, Wendland C2) and of density
   diffusion (none, Molteni & Colagrossi 2009, Fourtakas et al. 2019)
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/wcsph,PairSPHWCSPH);
// clang-format on
#else

#ifndef SEAWALL_PAIR_SPH_WCSPH_H
#define SEAWALL_PAIR_SPH_WCSPH_H

#include "pair.h"

// eval_block() is compiled twice on x86-64 Linux with GCC, for AVX2 and for the baseline
// (SSE2), and the loader picks the one the CPU runs (an ifunc): the shipped build stays
// portable. Contraction to FMA is off (Makefile), so both give the same numbers to the bit.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define SEAWALL_TARGET_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SEAWALL_TARGET_CLONES
#endif

namespace LAMMPS_NS {

namespace SPHWCSPH {
  // odd Taylor coefficients of (1 + s)^(1/7): binom(1/7, k) for k = 1, 3, 5, 7
  constexpr double A7 = 1.0 / 7.0;
  constexpr double H1 = A7;
  constexpr double H3 = A7 * (A7 - 1.0) * (A7 - 2.0) / 6.0;
  constexpr double H5 = H3 * (A7 - 3.0) * (A7 - 4.0) / 20.0;
  constexpr double H7 = H5 * (A7 - 5.0) * (A7 - 6.0) / 42.0;
  // the series is used for |s| <= SMAX (truncation below 1e-9 of the term)
  constexpr double SMAX = 0.1;
}    // namespace SPHWCSPH

class PairSPHWCSPH : public Pair {
 public:
  enum { LUCY, CUBIC, WENDLAND };
  enum { DIFF_NONE, DIFF_MOLTENI, DIFF_FOURTAKAS };

  PairSPHWCSPH(class LAMMPS *, const char *name = "sph/wcsph");
  ~PairSPHWCSPH() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // kernel W(r) [1/length^dim] and dW/dr / r [1/length^(dim+2)] for support (cutoff) `support`
  static double kernel(int kind, double r, double support, int dim);
  static double kernel_gradient_over_r(int kind, double r, double support, int dim);

 protected:
  const char *stylename;    // in error messages: sph/wcsph, or a derived style's name
  int kernel_kind, diffusion;
  double delta;      // density diffusion coefficient [-]
  double gvec[3];    // body acceleration for the hydrostatic correction [length/time^2]
  int gravity_set;

  double *rho0, *soundspeed, *B;
  double **cut, **viscosity;
  int **ddt;    // 1: this type pair gets the density diffusion term
  // per type pair, set in init_one
  double **wcoef;    // kernel normalisation folded with 1/h powers
  double **hdiff;    // 2 delta h cbar: the diffusion prefactor [length^2/time]
  double **eta2;     // (0.1 h)^2 [length^2]
  double **csum;     // c0_i + c0_j [velocity]
  double **rhoH0;    // reference density of the hydrostatic correction [mass/volume]
  double **sH;       // rho0 / B [time^2/length^2]: s = sH g.r_ij

  // the per type-pair constants of the pair loop, one struct per (i type, j type), contiguous
  // used: 1 once init_one set it (under pair hybrid, only the type pairs the hybrid maps
  // to this style; its setflag may hold others that a later pair_coeff gave to another style)
  struct TypePair {
    double cutsq, H, wc, avisc, hd, eta2, rhoH, sH, mj, used;
  };
  TypePair *tpair;    // [(ntypes + 1) * (ntypes + 1)]

  double *prho;    // p_i / rho_i^2 of owned and ghost atoms, once per step
  int nmax_prho;

  // the blocked pair loop (eval_block): one record per owned and ghost atom and a sink,
  // written once per step, {x, y, vx, vy, [z, vz,] rho, p/rho^2, 1/rho, m}, and one of its
  // sums, {fx, fy, [fz, 0,] drho, -2 desph}
  double *pack, *sums;
  int nmax_pack;
  // the blocked loop's steps, {i, j1, j2}: each atom's list two entries at a time (an odd
  // list's last entry paired with the sink), made again when the list or the ghosts change
  int *steps;
  bigint nsteps, maxsteps, steps_ncalls;
  class NeighList *steps_list;
  int steps_nall;
  void make_steps(int nall);
  // how the type pairs this style has coefficients for differ: UNIFORM, all the same;
  // MIXED, only in alpha and ddt (the blocked loop gathers those per neighbour); GENERAL,
  // in support or rho0/c0 too (the per-pair loop eval)
  enum { UNIFORM, MIXED, GENERAL };
  int typemix;
  int typemix_known;
  int tpfirst;    // tpair index of a type pair with coefficients (its constants: UNIFORM, MIXED)
  void classify_type_pairs();

  // max over pairs within the support of |v_ij . r_ij| / (r_ij^2 + eta^2) [1/time], for the
  // viscous CFL term of fix sph/integrate; computed only while want_viscmax is set
  int want_viscmax;
  double viscmax;

  // how many compute() calls took the blocked loop (a double for extract(): the tests check
  // which loop they exercised)
  double nblocked;

  void allocate();
  void compute_blocked();     // pair_sph_wcsph_block.cpp
  void compute_per_pair();    // pair_sph_wcsph_pair.cpp
  template <int KERNEL, int DIFF, int NEWTON, int EVFLAG, int VISCMAX> void eval();
  template <int DIM, int KERNEL, int DIFF, int MIX> SEAWALL_TARGET_CLONES void eval_block();
};

}    // namespace LAMMPS_NS

#endif
#endif
