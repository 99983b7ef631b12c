#include "host/pipeline/option_names.h"

#include <span>
#include <string>

#include "host/common/errors.h"

namespace meshwave::pipeline {
namespace {

// The value whose name is `name` in `names`, else UsageError
// "unknown <what> '<name>' (choices: a, b, c)".
template <typename E>
E parse_choice(std::string_view what, std::string_view name, std::span<const EnumName<E>> names) {
  std::string listed;
  for (const EnumName<E>& choice : names) {
    if (name == choice.name) return choice.value;
    listed += (listed.empty() ? "" : ", ") + std::string(choice.name);
  }
  throw UsageError("unknown " + std::string(what) + " '" + std::string(name) + "' (choices: " + listed + ")");
}

}  // namespace

Backend parse_backend(std::string_view name) {
  return parse_choice<Backend>("backend", name, kBackendNames);
}

sampling::SamplingMode parse_sampling_mode(std::string_view name) {
  return parse_choice<sampling::SamplingMode>("sampling mode", name, sampling::kSamplingModeNames);
}

param::Method parse_param_method(std::string_view name) {
  if (name == "mean_value" || name == "mean-value") return param::Method::mean_value;
  return parse_choice<param::Method>("parameterization method", name, param::kMethodNames);
}

param::Solver parse_param_solver(std::string_view name) {
  return parse_choice<param::Solver>("solver", name, param::kSolverNames);
}

wavelet::Family parse_family(std::string_view name) {
  return parse_choice<wavelet::Family>("wavelet family", name, wavelet::kFamilyNames);
}

wavelet::Mode parse_mode(std::string_view name) {
  return parse_choice<wavelet::Mode>("wavelet mode", name, wavelet::kModeNames);
}

EditFrames parse_edit_frames(std::string_view name) {
  return parse_choice<EditFrames>("frames", name, kEditFramesNames);
}

FilterTransform parse_filter_transform(std::string_view name) {
  return parse_choice<FilterTransform>("filter transform", name, kFilterTransformNames);
}

DetailTransform parse_detail_transform(std::string_view name) {
  return parse_choice<DetailTransform>("detail transform", name, kDetailTransformNames);
}

DetailFrames parse_detail_frames(std::string_view name) {
  return parse_choice<DetailFrames>("detail frames", name, kDetailFramesNames);
}

}  // namespace meshwave::pipeline
