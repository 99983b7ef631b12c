// The names a user types for each option (the CLI's flags, the library API's
// strings, the "wavelet" of a filter file), and one parser each. Every parser
// throws UsageError naming the value and the choices, so one mistake gives one
// exit code (2) wherever it is made. The stages take the enums; only the
// front-ends (tools/, host/api) and the pipeline's own name lookups parse.
// The names printed back in reports are each stage's `to_string`.
#pragma once

#include <string_view>

#include "host/common/backend.h"
#include "host/param/parameterize.h"
#include "host/pipeline/session.h"
#include "host/pipeline/transfer.h"
#include "host/sampling/sample.h"
#include "host/wavelet/dwt.h"

namespace meshwave::pipeline {

// "gpu" | "cpu".
Backend parse_backend(std::string_view name);
// "regular" | "zhou" | "adaptive" | "adaptive-literal".
sampling::SamplingMode parse_sampling_mode(std::string_view name);
// "meanvalue" (also "mean_value", "mean-value") | "uniform" | "cotangent" | "stretch".
param::Method parse_param_method(std::string_view name);
// "amg" | "umfpack" | "sparselu".
param::Solver parse_param_solver(std::string_view name);
// "haar" | "db2" | "db3" | "db4" | "cdf97".
wavelet::Family parse_family(std::string_view name);
// "periodization" | "symmetric".
wavelet::Mode parse_mode(std::string_view name);
// "world" | "local" (EditOptions' frames of the details).
EditFrames parse_edit_frames(std::string_view name);
// "stationary" | "decimated" (SessionOptions' filter transform).
FilterTransform parse_filter_transform(std::string_view name);
// "wavelet" | "fourier".
DetailTransform parse_detail_transform(std::string_view name);
// "normal" | "local" | "world".
DetailFrames parse_detail_frames(std::string_view name);

}  // namespace meshwave::pipeline
