// Internal: command-line parameters of the disc column shared by the `settling-front` and
// `settling` problems (see settling.hpp; Hutchison, Price & Laibe 2018, MNRAS 476, 2186, §4.2).
#pragma once

#include <vector>

#include "multigrain/analytic/settling.hpp"
#include "multigrain/common/params.hpp"

namespace multigrain::analytic {

/// --mstar, --R, --HR, --rhog0, --rhograin, --zmax, --smin, --smax, --species, --sizes, --dtg.
std::vector<ParamSpec> settling_disc_param_specs();
/// The disc from validated values (sizes in µm on the command line, cm in SettlingDisc).
SettlingDisc settling_disc_from(const ParamValues& values);

}  // namespace multigrain::analytic
