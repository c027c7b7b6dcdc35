// The dynamic allowances of the design codes a study's DAFs are compared with. Each is a DAF
// (1 + IM, 1 + DLA): what a code multiplies a static load effect by. They apply to load effects
// (moments, shears, reactions), not to deflections, whose DAF bridgemc reports beside them.
//  - AASHTO LRFD (3.6.2.1): IM = 0.33 for every component but deck joints and fatigue;
//  - CHBDC (CSA S6, 3.8.4.5.3): DLA = 0.40 for one axle, 0.30 for two, 0.25 for three or more;
//  - AASHTO Standard Specifications (3.8.2.1): I = 50 / (L + 125), L in ft, at most 0.30;
//    in SI I = 15.24 / (L + 38.1), L the loaded span in m: one per span length of the deck.
#pragma once

#include <string>
#include <vector>

#include "bridgemc/case_config.hpp"

namespace bridgemc::study {

struct Allowance {
  std::string name;  // "AASHTO LRFD, IM = 0.33"
  double daf = 1;
};

// The allowances for the base case's deck and vehicle (its axle count, its spans).
std::vector<Allowance> DesignAllowances(const CaseConfig& base);

}  // namespace bridgemc::study
