#include "reefmap/core/semantics/fusion_model.h"

#include <utility>

namespace reefmap {
namespace {

constexpr std::pair<FusionModel, const char*> kFusionModelNames[] = {
    {FusionModel::kBinaryLogOdds, "binary_logodds"},
    {FusionModel::kMulticlassLogOdds, "multiclass_logodds"},
    {FusionModel::kBayesian, "bayesian"},
    {FusionModel::kMajority, "majority"},
};
constexpr std::pair<HistogramPolicy, const char*> kHistogramPolicyNames[] = {
    {HistogramPolicy::kMajorityLabel, "majority_label"},
    {HistogramPolicy::kLabelFraction, "label_fraction"},
};
constexpr std::pair<BayesianLikelihood, const char*> kBayesianLikelihoodNames[] = {
    {BayesianLikelihood::kMeasurement, "measurement"},
    {BayesianLikelihood::kConfusion, "confusion"},
};
constexpr std::pair<IsmLogOdds, const char*> kIsmLogOddsNames[] = {
    {IsmLogOdds::kFromProbabilities, "from_probabilities"},
    {IsmLogOdds::kThesisPrinted, "thesis_printed"},
};

template <typename Enum, std::size_t N>
const char* NameOf(const std::pair<Enum, const char*> (&table)[N], Enum value) {
  for (const auto& entry : table) {
    if (entry.first == value) return entry.second;
  }
  return "invalid";
}

template <typename Enum, std::size_t N>
Status Parse(const std::pair<Enum, const char*> (&table)[N], const char* what,
             const std::string& name, Enum* value) {
  std::string valid;
  for (const auto& entry : table) {
    if (name == entry.second) {
      *value = entry.first;
      return Status::Ok();
    }
    valid += valid.empty() ? "" : ", ";
    valid += entry.second;
  }
  return Status::Error("unknown " + std::string(what) + " '" + name + "' (valid: " + valid + ")");
}

}  // namespace

const char* FusionModelName(FusionModel model) { return NameOf(kFusionModelNames, model); }
const char* HistogramPolicyName(HistogramPolicy policy) {
  return NameOf(kHistogramPolicyNames, policy);
}
const char* BayesianLikelihoodName(BayesianLikelihood likelihood) {
  return NameOf(kBayesianLikelihoodNames, likelihood);
}
const char* IsmLogOddsName(IsmLogOdds values) { return NameOf(kIsmLogOddsNames, values); }

Status ParseFusionModel(const std::string& name, FusionModel* model) {
  return Parse(kFusionModelNames, "fusion model", name, model);
}
Status ParseHistogramPolicy(const std::string& name, HistogramPolicy* policy) {
  return Parse(kHistogramPolicyNames, "histogram policy", name, policy);
}
Status ParseBayesianLikelihood(const std::string& name, BayesianLikelihood* likelihood) {
  return Parse(kBayesianLikelihoodNames, "bayesian likelihood", name, likelihood);
}
Status ParseIsmLogOdds(const std::string& name, IsmLogOdds* values) {
  return Parse(kIsmLogOddsNames, "ism log-odds preset", name, values);
}

}  // namespace reefmap
