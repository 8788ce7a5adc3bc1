// Helpers shared by the plugin fixes: keyword parsing with LIGGGHTS-style
// errors, and the walls a fix sees (its own planes plus LIGGGHTS primitive
// walls read from fix wall/gran, so users need not repeat their geometry).
#ifndef GF_FIX_UTIL_H
#define GF_FIX_UTIL_H

#include "pointers.h"

namespace LAMMPS_NS {
class Fix;
}

#include <string>
#include <vector>

namespace gfPlugins {

// Parses a real; the error names the fix style and keyword so a typo in a
// long input script can be found from the message alone.
double argReal(LAMMPS_NS::Error *error, const char *style, const char *keyword,
               const char *text);
int argInt(LAMMPS_NS::Error *error, const char *style, const char *keyword,
           const char *text);
bool argYesNo(LAMMPS_NS::Error *error, const char *style, const char *keyword,
              const char *text);
// Errors unless at least n values follow keyword arg[i].
void needValues(LAMMPS_NS::Error *error, const char *style, int narg, int i,
                int n, const char *keyword, const char *what);
[[noreturn]] void fail(LAMMPS_NS::Error *error, const std::string &msg);

struct WallContact {
  double overlap; // > 0 when touching
  double n[3];    // unit normal, from the wall toward the particle centre
  int wall;       // index of the wall in the WallSet
};

// Planes given to the fix (point + normal) and, optionally, the primitive
// walls of every fix wall/gran; mesh walls are not read (see the doc pages).
class WallSet : protected LAMMPS_NS::Pointers {
public:
  explicit WallSet(LAMMPS_NS::LAMMPS *lmp) : Pointers(lmp) {}
  void addPlane(const double *p, const double *n);
  void setReadPrimitive(bool v) { readPrimitive_ = v; }
  // The wall keywords every wall-aware style shares: 'wall plane px py pz
  // nx ny nz' and 'primitive_walls yes|no'. Returns the number of
  // arguments consumed at arg[i], 0 when arg[i] is not one of them.
  int parseKeyword(const char *style, int narg, char **arg, int i);
  // Called from Fix::init(): collects the LIGGGHTS primitive walls.
  void init();
  int count() const;
  // Appends contacts (overlap > -skin) of a sphere at x with radius r.
  void contacts(const double *x, double r, double skin,
                std::vector<WallContact> &out);

private:
  struct Plane {
    double p[3], n[3];
  };
  std::vector<Plane> planes_;
  std::vector<LAMMPS_NS::Fix *> primitive_;
  bool readPrimitive_ = true;
};

} // namespace gfPlugins

#endif
