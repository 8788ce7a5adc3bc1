/*---------------------------------------------------------------------------*\
    Volume of a sphere inside an axis-aligned box (plain C++, no OpenFOAM),
    for the divided void fraction (SPEC section 4, third method) on box
    cells. The volume is a continuous function of the sphere's position, so
    the porosity of a moving particle changes smoothly, where a porosity
    made of sample points jumps by one point's share whenever a point
    crosses a face (into eq. 3's d(eps)/dt). Measured on the vertical pipe:
    the jumps are not what makes its pressure fluctuate (inlet rms 0.29 MPa
    at dt 1e-5 s and 28-30 kPa at 5e-5 s over the first 0.1 s of gas, the
    same with either shares), but the exact shares cost a fifth.

    octant(a, b, c, R): volume of {x < a, y < b, z < c} inside the sphere of
    radius R centred at the origin, by Gauss-Legendre quadrature along x of
    the exact area of the disc slice in the quadrant {y < b, z < c},
    split where that area has a kink (the slice radius passing |b|, |c| or
    the corner's distance), so the integrand is smooth on every piece.
    A box's volume is the inclusion-exclusion of eight octants: boxes that
    tile space get volumes that add up to the sphere's.
\*---------------------------------------------------------------------------*/

#ifndef granularSphereBoxOverlap_H
#define granularSphereBoxOverlap_H

#include <algorithm>
#include <cmath>

namespace Foam
{
namespace granular
{
namespace sphereBox
{

constexpr double pi = 3.14159265358979323846;

// Area of {y < b} inside the disc of radius s
inline double segment(double b, double s)
{
    if (b <= -s) return 0;
    if (b >= s) return pi*s*s;
    return s*s*std::acos(-b/s) + b*std::sqrt(s*s - b*b);
}

// Area of {y > b, z > c} inside the disc of radius s
inline double upperCorner(double b, double c, double s)
{
    const double s2 = s*s;
    if (b >= s || c >= s) return 0;
    if (b*b + c*c < s2)
    {
        // corner inside the disc: Green's theorem along z = c, the arc and
        // y = b
        const double yt = std::sqrt(s2 - c*c);
        const double zt = std::sqrt(s2 - b*b);
        const double phiA = std::atan2(c, yt);
        const double phiB = std::atan2(zt, b);
        return 0.5*(s2*(phiB - phiA) - c*yt + 2*b*c - b*zt);
    }
    // corner outside: the half-planes' complements meet outside the disc
    const double full = pi*s2;
    if (b >= 0 && c >= 0) return 0;
    if (b >= 0) return full - segment(b, s);
    if (c >= 0) return full - segment(c, s);
    return full - segment(b, s) - segment(c, s);
}

// Area of {y < b, z < c} inside the disc of radius s (b, c may be +-inf)
inline double quadrant(double b, double c, double s)
{
    if (s <= 0) return 0;
    const bool bFree = b >= s, cFree = c >= s;
    if (bFree && cFree) return pi*s*s;
    if (bFree) return segment(c, s);
    if (cFree) return segment(b, s);
    return upperCorner(-b, -c, s);
}

// Volume of {x > a} inside the unit ball (a cap)
inline double capUnit(double a)
{
    if (a >= 1) return 0;
    if (a <= -1) return 4.0/3.0*pi;
    const double h = 1 - a;
    return pi*h*h*(3 - h)/3;
}

// Volume of {x > a, y > b} inside the unit ball, closed form: the slice
// area s^2 acos(b/s) - b sqrt(s^2 - b^2), s^2 = 1 - x^2, integrated in x
// from a to w0 = sqrt(1 - b^2) (by parts; for b > 0)
inline double wedgeUnit(double a, double b)
{
    if (b < 0) return capUnit(a) - wedgeUnit(a, -b);
    if (b >= 1) return 0;
    const double w02 = 1 - b*b, w0 = std::sqrt(w02);
    if (a >= w0) return 0;
    if (b == 0) return 0.5*capUnit(a);
    const double Fw0 = pi*(2 - 3*b + b*b*b)/6;
    if (a <= -w0) return 2*Fw0;
    const double W = std::sqrt(std::max(w02 - a*a, 0.0));
    const double s = std::sqrt(1 - a*a);
    const double Fa =
        (a - a*a*a/3)*std::acos(std::min(b/s, 1.0))
      - b/3*(w02 + 2)*std::asin(std::max(-1.0, std::min(a/w0, 1.0)))
      - 2.0/3.0*b*a*W + 2.0/3.0*std::atan2(b*a, W);
    return Fw0 - Fa;
}

// Volume of {x < a, y < b, z < c} inside the sphere of radius R at 0
inline double octant(double a, double b, double c, double R)
{
    if (a <= -R || b <= -R || c <= -R) return 0;
    const double V = 4.0/3.0*pi*R*R*R;
    const bool aFree = a >= R, bFree = b >= R, cFree = c >= R;
    if (aFree && bFree && cFree) return V;
    // integrate along a bounded axis; the caps (one plane) are exact
    if (aFree)
    {
        if (bFree) std::swap(a, c);
        else std::swap(a, b);
    }
    const double R2 = R*R;
    if ((b >= R) && (c >= R))
    {
        // cap {x < a}
        const double h = R + a;
        return pi*h*h*(3*R - h)/3;
    }
    if (c >= R)
    {
        // two planes: {x < a, y < b} = {x' > -a, y' > -b}, closed form
        return R*R*R*wedgeUnit(-a/R, -b/R);
    }

    // kinks of the slice area along x: slice radius s(x) = |b|, |c|, or
    // the corner's distance sqrt(b^2 + c^2)
    double cut[8];
    int n = 0;
    cut[n++] = -R;
    const double ks[3] = {b*b, c*c, b*b + c*c};
    for (const double k2 : ks)
    {
        if (k2 < R2)
        {
            const double x = std::sqrt(R2 - k2);
            if (-x > -R && -x < a) cut[n++] = -x;
            if (x > -R && x < a) cut[n++] = x;
        }
    }
    cut[n++] = std::min(a, R);
    for (int i = 1; i < n; ++i)
    {
        // insertion sort (at most 8 entries)
        const double v = cut[i];
        int j = i;
        for (; j > 0 && cut[j - 1] > v; --j) cut[j] = cut[j - 1];
        cut[j] = v;
    }

    // 10-point Gauss-Legendre on every piece in x = xm + hm t (3 - t^2)/2:
    // the slice area goes like (distance to a kink)^(3/2) at a piece's
    // ends, which the cubic map makes smooth (and a polynomial integrand
    // stays one, integrated exactly). Three planes only (the two-plane
    // volume has the closed form above): 3e-7 of the sphere's volume at
    // worst against a 4e5-point midpoint rule, where a sampled sphere's
    // share is 1/32. Boxes that tile space add up to the sphere's volume
    // to round-off whatever the quadrature error (shared faces give the
    // same octants).
    static const double xg[10] = {
        -0.9739065285171717, -0.8650633666889845, -0.6794095682990244,
        -0.4333953941292472, -0.1488743389816312, 0.1488743389816312,
        0.4333953941292472, 0.6794095682990244, 0.8650633666889845,
        0.9739065285171717};
    static const double wg[10] = {
        0.0666713443086881, 0.1494513491505804, 0.2190863625159820,
        0.2692667193099965, 0.2955242247147530, 0.2955242247147530,
        0.2692667193099965, 0.2190863625159820, 0.1494513491505804,
        0.0666713443086881};
    double vol = 0;
    for (int i = 0; i + 1 < n; ++i)
    {
        const double x0 = cut[i], x1 = cut[i + 1];
        if (x1 <= x0) continue;
        const double hm = 0.5*(x1 - x0), xm = 0.5*(x1 + x0);
        double sum = 0;
        for (int q = 0; q < 10; ++q)
        {
            const double t = xg[q];
            const double x = xm + hm*0.5*t*(3 - t*t);
            const double s = std::sqrt(std::max(R2 - x*x, 0.0));
            sum += wg[q]*1.5*(1 - t*t)*quadrant(b, c, s);
        }
        vol += hm*sum;
    }
    return vol;
}

// Volume of the box [lo, hi] (relative to the centre) inside the sphere of
// radius R at 0: inclusion-exclusion of octants
inline double boxVolume(const double lo[3], const double hi[3], double R)
{
    double v = 0;
    for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
    {
        const double sgn = ((i + j + k) % 2) ? -1.0 : 1.0;
        v += sgn*octant(i ? lo[0] : hi[0], j ? lo[1] : hi[1],
                        k ? lo[2] : hi[2], R);
    }
    return v;
}

} // namespace sphereBox
} // namespace granular
} // namespace Foam

#endif
