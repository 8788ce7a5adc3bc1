/*---------------------------------------------------------------------------*\
Class
    Foam::granular::granularParcels

Description
    The particles that one fluid rank works on in a coupling step: those
    whose centre lies in one of its cells (owned) and, for models that
    spread a particle over several cells, those that merely overlap its
    cells (halo). Each keeps the DEM rank and local index it came from so
    that its fluid force returns to exactly one place.
\*---------------------------------------------------------------------------*/

#ifndef granularParcels_H
#define granularParcels_H

#include "pointField.H"
#include "vectorField.H"
#include "scalarField.H"
#include "labelList.H"
#include "boolList.H"

namespace Foam
{
namespace granular
{

struct granularParcels
{
    pointField x;
    vectorField v;
    vectorField omega;
    scalarField r;
    labelList tag;
    labelList origProc;
    labelList origIndex;
    labelList cell;   // local cell holding the centre, -1 for halo copies
    //- Drag impulse the fluid promised the particle at the last exchange
    //  minus what it received over the DEM steps since [N s]: the fluid
    //  owes it this much (fix couple/granular)
    vectorField pending;
    boolList owned;   // centre in one of this rank's cells

    label size() const { return x.size(); }

    void setSize(label n)
    {
        x.setSize(n); v.setSize(n); omega.setSize(n); r.setSize(n);
        pending.setSize(n, Zero);
        tag.setSize(n); origProc.setSize(n); origIndex.setSize(n);
        cell.setSize(n, -1); owned.setSize(n, false);
    }
};

} // End namespace granular
} // End namespace Foam

#endif
