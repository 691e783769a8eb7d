#include "group_types.h"

#include "atom.h"
#include "force.h"
#include "lammps.h"
#include "pair.h"

#include <mpi.h>

using namespace LAMMPS_NS;

namespace Seawall {

GroupTypes group_types(LAMMPS *lmp, int fluid_bit, int boundary_bit)
{
  Atom *atom = lmp->atom;
  const int ntypes = atom->ntypes;
  std::vector<int> in_fluid(ntypes + 1, 0), in_bound(ntypes + 1, 0);
  bigint nboth = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const int m = atom->mask[i];
    if (m & fluid_bit) in_fluid[atom->type[i]] = 1;
    if (m & boundary_bit) in_bound[atom->type[i]] = 1;
    if ((m & fluid_bit) && (m & boundary_bit)) nboth++;
  }
  GroupTypes out{std::vector<int>(ntypes + 1, 0), std::vector<int>(ntypes + 1, 0), 0};
  MPI_Allreduce(in_fluid.data(), out.fluid.data(), ntypes + 1, MPI_INT, MPI_MAX, lmp->world);
  MPI_Allreduce(in_bound.data(), out.boundary.data(), ntypes + 1, MPI_INT, MPI_MAX, lmp->world);
  MPI_Allreduce(&nboth, &out.in_both, 1, MPI_LMP_BIGINT, MPI_SUM, lmp->world);
  return out;
}

std::pair<int, int> short_type_pair(LAMMPS *lmp, const GroupTypes &types, double range,
                                    double rel_tol)
{
  const int ntypes = static_cast<int>(types.fluid.size()) - 1;
  const double limit = range * range * (1.0 - rel_tol);
  for (int it = 1; it <= ntypes; it++)
    for (int jt = 1; jt <= ntypes; jt++)
      if (types.fluid[it] && types.boundary[jt] && lmp->force->pair->cutsq[it][jt] < limit)
        return {it, jt};
  return {0, 0};
}

}    // namespace Seawall
