#include "forceModel.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(forceModel, 0);
defineRunTimeSelectionTable(forceModel, dictionary);
}
}

Foam::granular::forceModel::forceModel
(
    const word& name,
    const dictionary& coeffs,
    const granularCoupling& coupling
)
:
    name_(name),
    coeffs_(coeffs),
    coupling_(coupling)
{}


void Foam::granular::forceModel::checkName
(
    const word& name,
    const dictionary& dict
)
{
    if (!dictionaryConstructorTablePtr_->found(name))
    {
        FatalIOErrorInFunction(dict)
            << "Unknown forceModel " << name << nl << nl
            << "Valid forceModel entries are :" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
}


Foam::autoPtr<Foam::granular::forceModel> Foam::granular::forceModel::New
(
    const word& name,
    const dictionary& dict,
    const granularCoupling& coupling
)
{
    checkName(name, dict);
    Info<< "Selecting forceModel " << name << endl;
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    return cstrIter()(name, dict.optionalSubDict(name + "Coeffs"), coupling);
}
