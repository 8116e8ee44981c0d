// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: adds ChialvoSundaresanKineticTheory to twoPhaseEulerFoam's
  table of phase RAS models (libphaseCompressibleTurbulenceModels); the type
  names below are the ones v1912's makeTurbulenceModelTypes gives that table.
\*---------------------------------------------------------------------------*/

#include "PhaseCompressibleTurbulenceModel.H"
#include "ThermalDiffusivity.H"
#include "EddyDiffusivity.H"
#include "phaseModel.H"
#include "RASModel.H"
#include "addToRunTimeSelectionTable.H"
#include "makeTurbulenceModel.H"
#include "ChialvoSundaresanKineticTheory.H"

namespace Foam
{
    typedef ThermalDiffusivity<PhaseCompressibleTurbulenceModel<phaseModel>>
        phaseModelPhaseCompressibleTurbulenceModel;
    typedef RASModel<EddyDiffusivity<phaseModelPhaseCompressibleTurbulenceModel>>
        RASphaseModelPhaseCompressibleTurbulenceModel;
}

makeTurbulenceModel
(
    phaseModelPhaseCompressibleTurbulenceModel, RAS, ChialvoSundaresanKineticTheory
);
