#include "dragModel.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(dragModel, 0);
defineRunTimeSelectionTable(dragModel, dictionary);
}
}

Foam::granular::dragModel::dragModel
(
    const dictionary& dict,
    const dictionary& coeffs
)
:
    coeffs_(coeffs)
{}

Foam::autoPtr<Foam::granular::dragModel> Foam::granular::dragModel::New
(
    const dictionary& dict
)
{
    const word modelType(dict.get<word>("dragModel"));

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown dragModel " << modelType << nl << nl
            << "Valid dragModel entries are :" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    Info<< "Selecting dragModel " << modelType << endl;

    return cstrIter()(dict, dict.optionalSubDict(modelType + "Coeffs"));
}
