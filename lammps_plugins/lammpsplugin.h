/* -*- c++ -*- ----------------------------------------------------------
   Our own declaration of the LAMMPS plugin ABI (the PyPI wheel ships no
   lammpsplugin.h). It must match what src/PLUGIN/plugin.cpp of the host
   LAMMPS expects: the struct layout, the v2 factory signature used for
   fix styles and the C-linkage initializer lammpsplugin_init().
------------------------------------------------------------------------- */

#ifndef SEAWALL_LAMMPSPLUGIN_H
#define SEAWALL_LAMMPSPLUGIN_H

#ifdef __cplusplus
extern "C" {
#endif

typedef void *(lammpsplugin_factory1)(void *);                 // pair, compute, ... (lmp)
typedef void *(lammpsplugin_factory2)(void *, int, char **);   // fix, compute (lmp, narg, arg)

typedef struct {
  const char *version;    // LAMMPS version string the plugin was built for
  const char *style;      // "fix", "pair", ...
  const char *name;       // style name used in input scripts
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;    // dlopen() handle, filled in by the loader
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
typedef void (*lammpsplugin_initfunc)(void *, void *, void *);

// called by the host after dlopen(): (LAMMPS *, dlopen handle, register function)
void lammpsplugin_init(void *, void *, void *);

#ifdef __cplusplus
}
#endif

#endif
