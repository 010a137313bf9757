#include "calibration/central_model.h"

#include "calibration/central_model_autodiff.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

using Factory = std::unique_ptr<CentralModel> (*)();
constexpr Factory kCentralModelFactories[] = {internal::MakeScaramuzzaModel, internal::MakeMeiModel,
                                              internal::MakeEucmModel,
                                              internal::MakeDoubleSphereModel};

}  // namespace

std::vector<std::string> CentralModelNames() {
  std::vector<std::string> names;
  for (Factory make : kCentralModelFactories) names.emplace_back(make()->Name());
  return names;
}

std::unique_ptr<CentralModel> MakeCentralModel(std::string_view name) {
  std::string known;
  for (Factory make : kCentralModelFactories) {
    std::unique_ptr<CentralModel> model = make();
    if (model->Name() == name) return model;
    known += (known.empty() ? "" : ", ") + std::string(model->Name());
  }
  throw core::InvalidOptions("unknown camera model \"" + std::string(name) + "\" (known: " + known +
                             ")");
}

}  // namespace omnilrf::calibration
