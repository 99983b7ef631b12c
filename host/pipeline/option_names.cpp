#include "host/pipeline/option_names.h"

#include <initializer_list>
#include <string>
#include <utility>

#include "host/common/errors.h"

namespace meshwave::pipeline {
namespace {

// The value whose name is `name` among `choices` (name, value), else
// UsageError "unknown <what> '<name>' (choices: a, b, c)".
template <typename T>
T parse_choice(std::string_view what, std::string_view name,
               std::initializer_list<std::pair<std::string_view, T>> choices) {
  std::string listed;
  for (const auto& [choice, value] : choices) {
    if (name == choice) return value;
    listed += (listed.empty() ? "" : ", ") + std::string(choice);
  }
  throw UsageError("unknown " + std::string(what) + " '" + std::string(name) + "' (choices: " + listed + ")");
}

}  // namespace

Backend parse_backend(std::string_view name) {
  return parse_choice<Backend>("backend", name, {{"gpu", Backend::gpu}, {"cpu", Backend::cpu}});
}

sampling::SamplingMode parse_sampling_mode(std::string_view name) {
  using sampling::SamplingMode;
  return parse_choice<SamplingMode>("sampling mode", name,
                                    {{"regular", SamplingMode::regular},
                                     {"zhou", SamplingMode::zhou},
                                     {"adaptive", SamplingMode::adaptive},
                                     {"adaptive-literal", SamplingMode::adaptive_literal}});
}

param::Method parse_param_method(std::string_view name) {
  if (name == "mean_value" || name == "mean-value") return param::Method::mean_value;
  return parse_choice<param::Method>("parameterization method", name,
                                     {{"meanvalue", param::Method::mean_value},
                                      {"uniform", param::Method::uniform},
                                      {"cotangent", param::Method::cotangent},
                                      {"stretch", param::Method::stretch}});
}

param::Solver parse_param_solver(std::string_view name) {
  return parse_choice<param::Solver>("solver", name,
                                     {{"amg", param::Solver::amg},
                                      {"umfpack", param::Solver::umfpack},
                                      {"sparselu", param::Solver::eigen_sparse_lu}});
}

wavelet::Family parse_family(std::string_view name) {
  using wavelet::Family;
  return parse_choice<Family>("wavelet family", name,
                              {{"haar", Family::haar},
                               {"db2", Family::db2},
                               {"db3", Family::db3},
                               {"db4", Family::db4},
                               {"cdf97", Family::cdf97}});
}

wavelet::Mode parse_mode(std::string_view name) {
  using wavelet::Mode;
  return parse_choice<Mode>("wavelet mode", name,
                            {{"periodization", Mode::periodization}, {"symmetric", Mode::symmetric}});
}

EditFrames parse_edit_frames(std::string_view name) {
  return parse_choice<EditFrames>("frames", name,
                                  {{"world", EditFrames::world}, {"local", EditFrames::local}});
}

DetailTransform parse_detail_transform(std::string_view name) {
  return parse_choice<DetailTransform>(
      "detail transform", name,
      {{"wavelet", DetailTransform::wavelet}, {"fourier", DetailTransform::fourier}});
}

DetailFrames parse_detail_frames(std::string_view name) {
  return parse_choice<DetailFrames>(
      "detail frames", name,
      {{"normal", DetailFrames::normal}, {"local", DetailFrames::local}, {"world", DetailFrames::world}});
}

}  // namespace meshwave::pipeline
