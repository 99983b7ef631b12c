// host/pipeline/option_names.h: every name a user types parses to its value
// and back through the stage's to_string, and every wrong name is a UsageError
// (exit code 2) that names the value and every choice.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/pipeline/option_names.h"

namespace meshwave {
namespace {

// The message of the UsageError `f` throws; a failure when it throws none or another kind.
std::string usage_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a UsageError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error thrown";
  return {};
}

void expect_names(const std::string& message, const std::vector<std::string>& words) {
  for (const auto& w : words)
    EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
}

TEST(OptionNames, EveryNameRoundTripsThroughToString) {
  for (const char* name : {"gpu", "cpu"}) EXPECT_STREQ(to_string(pipeline::parse_backend(name)), name);
  for (const char* name : {"regular", "zhou", "adaptive", "adaptive-literal"})
    EXPECT_STREQ(sampling::to_string(pipeline::parse_sampling_mode(name)), name);
  for (const char* name : {"meanvalue", "uniform", "cotangent", "stretch"})
    EXPECT_STREQ(to_string(pipeline::parse_param_method(name)), name);
  for (const char* name : {"amg", "umfpack", "sparselu"})
    EXPECT_STREQ(to_string(pipeline::parse_param_solver(name)), name);
  for (const char* name : {"haar", "db2", "db3", "db4", "cdf97"})
    EXPECT_STREQ(wavelet::to_string(pipeline::parse_family(name)), name);
  for (const char* name : {"periodization", "symmetric"})
    EXPECT_STREQ(wavelet::to_string(pipeline::parse_mode(name)), name);
  for (const char* name : {"world", "local"})
    EXPECT_STREQ(pipeline::to_string(pipeline::parse_edit_frames(name)), name);
  for (const char* name : {"wavelet", "fourier"})
    EXPECT_STREQ(pipeline::to_string(pipeline::parse_detail_transform(name)), name);
  for (const char* name : {"normal", "local", "world"})
    EXPECT_STREQ(pipeline::to_string(pipeline::parse_detail_frames(name)), name);
}

TEST(OptionNames, TheMeanValueMethodHasItsSpellings) {
  EXPECT_EQ(pipeline::parse_param_method("mean_value"), param::Method::mean_value);
  EXPECT_EQ(pipeline::parse_param_method("mean-value"), param::Method::mean_value);
}

// One kind of error for every option, so a typo gives exit code 2 wherever it is made
// (the parameterization's names gave InputError, exit code 1, before).
TEST(OptionNames, AWrongNameIsAUsageErrorNamingTheValueAndTheChoices) {
  expect_names(usage_error_of([] { pipeline::parse_backend("tpu"); }), {"backend", "'tpu'", "gpu, cpu"});
  expect_names(usage_error_of([] { pipeline::parse_sampling_mode("uniform"); }),
               {"sampling mode", "'uniform'", "regular, zhou, adaptive, adaptive-literal"});
  expect_names(usage_error_of([] { pipeline::parse_param_method("lscm"); }),
               {"parameterization method", "'lscm'", "meanvalue, uniform, cotangent, stretch"});
  expect_names(usage_error_of([] { pipeline::parse_param_solver("mumps"); }),
               {"solver", "'mumps'", "amg, umfpack, sparselu"});
  expect_names(usage_error_of([] { pipeline::parse_family("db7"); }),
               {"wavelet family", "'db7'", "haar, db2, db3, db4, cdf97"});
  expect_names(usage_error_of([] { pipeline::parse_mode("zero"); }),
               {"wavelet mode", "'zero'", "periodization, symmetric"});
  expect_names(usage_error_of([] { pipeline::parse_edit_frames("tangent"); }),
               {"frames", "'tangent'", "world, local"});
  expect_names(usage_error_of([] { pipeline::parse_detail_transform("dct"); }),
               {"detail transform", "'dct'", "wavelet, fourier"});
  expect_names(usage_error_of([] { pipeline::parse_detail_frames("tangent"); }),
               {"detail frames", "'tangent'", "normal, local, world"});
  // Names are exact: no case folding, no trimming.
  usage_error_of([] { pipeline::parse_backend("GPU"); });
  usage_error_of([] { pipeline::parse_family(" db3"); });
}

}  // namespace
}  // namespace meshwave
