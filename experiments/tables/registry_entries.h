// One factory per experiment file; registry.cc lists them in report order.
#pragma once

#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables {

Experiment Table51();
Experiment Table52();
Experiment Table53();
Experiment Fig54();
Experiment Fig56();
Experiment Fig58();
Experiment Fig59();
Experiment Table57();
Experiment Table58();
Experiment Table55();
Experiment Table55Sim();
Experiment Table56();
Experiment Table54();
Experiment Eq57();
Experiment Table510();
Experiment Fig517();
Experiment Table59();
Experiment Fig516();
Experiment RealOmniCentre();
Experiment RealOmnidir();
Experiment RealIntrinsics();
Experiment RealBasinIntel();
Experiment RealBasinAces();
Experiment RealRelations();
Experiment RealPeopleTracking();
Experiment ThesisAppearanceExamples();
Experiment Table511();
Experiment Table512();
Experiment Table513();
Experiment Table514();
Experiment PedestrianAblation();

}  // namespace omnilrf::experiments::tables
