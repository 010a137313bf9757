#include "experiments/tables/experiment.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

const std::vector<Experiment>& Registry() {
  static const std::vector<Experiment> registry = {
      Table51(),
      Table52(),
      Table53(),
      Fig54(),
      Fig56(),
      Fig58(),
      Fig59(),
      Table57(),
      Table58(),
      Table55(),
      Table55Sim(),
      Table56(),
      Table54(),
      Eq57(),
      Table510(),
      Fig517(),
      Table59(),
      Fig516(),
      RealOmniCentre(),
      RealOmnidir(),
      RealIntrinsics(),
      RealBasinIntel(),
      RealBasinAces(),
      RealRelations(),
      RealPeopleTracking(),
      ThesisAppearanceExamples(),
      Table511(),
      Table512(),
      Table513(),
      Table514(),
      PedestrianAblation(),
  };
  return registry;
}

}  // namespace omnilrf::experiments::tables
