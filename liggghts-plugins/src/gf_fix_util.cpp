#include "gf_fix_util.h"

#include "error.h"
#include "fix.h"
#include "modify.h"
#include "primitive_wall.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

// fix_wall_gran.h cannot be included against the installed headers (it pulls
// in generated style headers that Debian does not ship), so only the exported,
// non-virtual accessor is declared. Fix is the first base of FixWallGran, so
// the Fix pointer is the FixWallGran pointer. primitiveWall() is NULL for
// mesh walls.
namespace LAMMPS_NS {
class FixWallGran {
public:
  class PrimitiveWall *primitiveWall();
};
} // namespace LAMMPS_NS

namespace gfPlugins {

void fail(LAMMPS_NS::Error *error, const std::string &msg) {
  error->all(FLERR, msg.c_str());
  std::abort(); // error->all does not return; this keeps [[noreturn]] true
}

double argReal(LAMMPS_NS::Error *error, const char *style, const char *keyword,
               const char *text) {
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !std::isfinite(v))
    fail(error, std::string("Illegal fix ") + style + " command: keyword '" +
                    keyword + "' expects a real number, got '" + text + "'");
  return v;
}

int argInt(LAMMPS_NS::Error *error, const char *style, const char *keyword,
           const char *text) {
  char *end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0')
    fail(error, std::string("Illegal fix ") + style + " command: keyword '" +
                    keyword + "' expects an integer, got '" + text + "'");
  return static_cast<int>(v);
}

bool argYesNo(LAMMPS_NS::Error *error, const char *style, const char *keyword,
              const char *text) {
  if (std::strcmp(text, "yes") == 0)
    return true;
  if (std::strcmp(text, "no") == 0)
    return false;
  fail(error, std::string("Illegal fix ") + style + " command: keyword '" +
                  keyword + "' expects 'yes' or 'no', got '" + text + "'");
}

void needValues(LAMMPS_NS::Error *error, const char *style, int narg, int i,
                int n, const char *keyword, const char *what) {
  if (i + n >= narg)
    fail(error, std::string("Illegal fix ") + style + " command: keyword '" +
                    keyword + "' needs " + what);
}

int WallSet::parseKeyword(const char *style, int narg, char **arg, int i) {
  const char *k = arg[i];
  if (strcmp(k, "wall") == 0) {
    needValues(error, style, narg, i, 7, k, "'plane px py pz nx ny nz'");
    if (strcmp(arg[i + 1], "plane") != 0)
      fail(error, std::string("Illegal fix ") + style +
                      " command: keyword 'wall' got '" + arg[i + 1] +
                      "'; allowed value is 'plane'");
    double p[3], n[3];
    for (int d = 0; d < 3; ++d) {
      p[d] = argReal(error, style, k, arg[i + 2 + d]);
      n[d] = argReal(error, style, k, arg[i + 5 + d]);
    }
    if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0)
      fail(error, std::string("Illegal fix ") + style +
                      " command: keyword 'wall' needs a non-zero normal");
    addPlane(p, n);
    return 8;
  }
  if (strcmp(k, "primitive_walls") == 0) {
    needValues(error, style, narg, i, 1, k, "'yes' or 'no'");
    setReadPrimitive(argYesNo(error, style, k, arg[i + 1]));
    return 2;
  }
  return 0;
}

void WallSet::addPlane(const double *p, const double *n) {
  Plane pl;
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3; ++k) {
    pl.p[k] = p[k];
    pl.n[k] = n[k] / len;
  }
  planes_.push_back(pl);
}

void WallSet::init() {
  primitive_.clear();
  if (!readPrimitive_)
    return;
  for (int i = 0; i < modify->nfix; ++i) {
    LAMMPS_NS::Fix *f = modify->fix[i];
    if (std::strncmp(f->style, "wall/gran", 9) != 0)
      continue;
    LAMMPS_NS::FixWallGran *w = reinterpret_cast<LAMMPS_NS::FixWallGran *>(f);
    if (w->primitiveWall())
      primitive_.push_back(f);
  }
}

int WallSet::count() const {
  return static_cast<int>(planes_.size() + primitive_.size());
}

void WallSet::contacts(const double *x, double r, double skin,
                       std::vector<WallContact> &out) {
  int idx = 0;
  for (const Plane &pl : planes_) {
    // Planes are one-sided: the particle lives on the side the normal
    // points to, which is how a user thinks of "the floor".
    const double h = (x[0] - pl.p[0]) * pl.n[0] + (x[1] - pl.p[1]) * pl.n[1] +
                     (x[2] - pl.p[2]) * pl.n[2];
    const double ov = r - h;
    if (ov > -skin) {
      WallContact c;
      c.overlap = ov;
      for (int k = 0; k < 3; ++k)
        c.n[k] = pl.n[k];
      c.wall = idx;
      out.push_back(c);
    }
    ++idx;
  }
  for (LAMMPS_NS::Fix *f : primitive_) {
    LAMMPS_NS::FixWallGran *w = reinterpret_cast<LAMMPS_NS::FixWallGran *>(f);
    double delta[3];
    double xx[3] = {x[0], x[1], x[2]};
    // LIGGGHTS returns the gap (negative on overlap) and the vector from the
    // particle centre to the wall.
    const double gap = w->primitiveWall()->resolveContact(xx, r, delta);
    const double len = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] +
                                 delta[2] * delta[2]);
    if (-gap > -skin && len > 0.0) {
      WallContact c;
      c.overlap = -gap;
      for (int k = 0; k < 3; ++k)
        c.n[k] = -delta[k] / len;
      c.wall = idx;
      out.push_back(c);
    }
    ++idx;
  }
}

} // namespace gfPlugins
