#include "couplingPairing.H"
#include "forceModel.H"
#include "Switch.H"
#include "DynamicList.H"
#include "IStringStream.H"

// SPEC section 3: the drag's exponent, the particles' other forces and the
// fluid's pressure term go together; this is the one place that says how
const Foam::granular::couplingPairing::combination
Foam::granular::couplingPairing::table[3] =
{
    {"A", "drag pressureGradient buoyancy", true, true, false, "-eps grad p"},
    {"B", "drag buoyancy", false, false, false, "-grad p"},
    {"studyLiteral", "drag", false, true, true, "-eps grad p + eps g"}
};


namespace
{

Foam::string listed(const Foam::wordList& l)
{
    Foam::string s("(");
    forAll(l, i)
    {
        s += (i ? " " : "") + l[i];
    }
    return s + ")";
}

} // namespace


Foam::wordList Foam::granular::couplingPairing::words(const char* list)
{
    IStringStream is(list);
    DynamicList<word> l;
    while (is.good())
    {
        word w;
        is >> w;
        if (!w.empty())
        {
            l.append(w);
        }
    }
    wordList out;
    out.transfer(l);
    return out;
}


bool Foam::granular::couplingPairing::sameSet
(
    const wordList& a,
    const wordList& b
)
{
    if (a.size() != b.size())
    {
        return false;
    }
    for (const word& w : a)
    {
        if (!b.found(w))
        {
            return false;
        }
    }
    return true;
}


Foam::string Foam::granular::couplingPairing::combinations()
{
    string s;
    for (const combination& c : table)
    {
        s += "    modelType " + word(c.name) + ": forceModels "
            + listed(words(c.forces)) + "; fluid " + c.fluid + "\n";
    }
    return s;
}


Foam::granular::couplingPairing::couplingPairing(const dictionary& dict)
:
    pairing_(nullptr)
{
    const bool typeGiven = dict.found("modelType");
    const word mt(dict.lookupOrDefault<word>("modelType", "B"));
    for (const combination& c : table)
    {
        if (mt == c.name)
        {
            pairing_ = &c;
        }
    }
    if (!pairing_)
    {
        FatalIOErrorInFunction(dict)
            << "Unknown modelType " << mt << nl << nl
            << "Valid modelType entries are :" << nl
            << "3(A B studyLiteral)" << exit(FatalIOError);
    }

    if (dict.found("forceModels"))
    {
        // One way to give the list: the list and the switches could
        // disagree
        if (dict.found("pressureGradientForce") || dict.found("buoyancy"))
        {
            FatalIOErrorInFunction(dict)
                << "Keyword forceModels lists the particle forces: give "
                << "either it or the older switches pressureGradientForce "
                << "and buoyancy, not both" << exit(FatalIOError);
        }
        const wordList list(dict.get<wordList>("forceModels"));
        forAll(list, i)
        {
            // a misspelt name lists the valid ones before anything else
            forceModel::checkName(list[i], dict);
            for (label j = 0; j < i; ++j)
            {
                if (list[j] == list[i])
                {
                    FatalIOErrorInFunction(dict)
                        << "forceModels " << listed(list).c_str()
                        << " lists " << list[i] << " twice"
                        << exit(FatalIOError);
                }
            }
        }
        // The forces that make a pairing (pairing A's list holds all of
        // them); any other model (a lift, an added mass) goes with every
        // pairing
        const wordList paired(words(table[0].forces));
        DynamicList<word> own;
        for (const word& w : list)
        {
            if (paired.found(w))
            {
                own.append(w);
            }
        }
        const combination* match = nullptr;
        for (const combination& c : table)
        {
            if (sameSet(own, words(c.forces)))
            {
                match = &c;
            }
        }
        if (!match || (typeGiven && match != pairing_))
        {
            FatalIOErrorInFunction(dict)
                << "forceModels " << listed(list).c_str()
                << (
                       typeGiven
                     ? " does not go with modelType " + mt
                     : string(" is not one of the pairings")
                   ).c_str()
                << ": a drag law balances a bed's weight only with the"
                << " matching particle forces and fluid pressure term"
                << nl << nl
                << "Valid combinations (SPEC section 3; modelType alone"
                << " selects its list) are :" << nl
                << combinations().c_str() << exit(FatalIOError);
        }
        pairing_ = match;
        forces_ = list;
        return;
    }

    // modelType alone: the pairing's list, which the older switches may
    // still edit (kept in the order drag, pressureGradient, buoyancy)
    const wordList own(words(pairing_->forces));
    const bool gradP = dict.lookupOrDefault<Switch>
    (
        "pressureGradientForce", own.found("pressureGradient")
    );
    const bool buoy = dict.lookupOrDefault<Switch>
    (
        "buoyancy", own.found("buoyancy")
    );
    DynamicList<word> l;
    l.append("drag");
    if (gradP) l.append("pressureGradient");
    if (buoy) l.append("buoyancy");
    forces_.transfer(l);

    if (pairing_->pureDrag && !gradP)
    {
        WarningInFunction
            << "modelType A without pressureGradientForce: the eps^(2-chi) "
            << "drag alone under-supports a suspension by the factor eps "
            << "(an inconsistent pairing, kept only for demonstration)."
            << endl;
    }
    if (!pairing_->pureDrag && gradP)
    {
        WarningInFunction
            << "pressureGradientForce with modelType " << mt << " counts "
            << "the pressure-gradient force twice (inconsistent pairing)."
            << endl;
    }
    if (buoy != own.found("buoyancy"))
    {
        WarningInFunction
            << "buoyancy " << Switch(buoy) << " with modelType " << mt
            << ": " << (buoy ? "the fluid equation carries eps g already"
                             : "the hydrostatic pressure taken out of p "
                               "reaches the particles only as buoyancy")
            << " (inconsistent pairing)." << endl;
    }
}
