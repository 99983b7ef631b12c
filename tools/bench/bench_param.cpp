// `meshwave bench --stage param [IN] [--vertices N] [--runs K] [--solver NAMES]`: the mean-value
// parameterization of generated discs (or of IN) by every linear solver: UMFPACK (AMD and nested
// dissection orderings), AMG-preconditioned GMRES and Eigen's SparseLU; median wall and thread CPU
// time over --runs, and how far each solver's uv are from the first's.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host/common/timings.h"
#include "host/param/parameterize.h"
#include "host/pipeline/option_names.h"
#include "tools/bench/meshes.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int bench_param(const Args& args) {
  const uint32_t n = uint32_t(args.int_or("vertices", 100000));
  const int runs = int(std::max(1LL, args.int_or("runs", 3)));
  const char* blas_threads = std::getenv("OPENBLAS_NUM_THREADS");
  struct Variant {
    const char* name;
    param::Solver solver;
    param::Ordering ordering;
  };
  // The first row is the reference of max_uv_difference_to_first.
  const Variant variants[] = {{"umfpack-amd", param::Solver::umfpack, param::Ordering::amd},
                              {"amg", param::Solver::amg, param::Ordering::amd},
                              {"umfpack-nd", param::Solver::umfpack, param::Ordering::nested_dissection},
                              {"sparselu", param::Solver::eigen_sparse_lu, param::Ordering::amd}};
  nlohmann::json results = nlohmann::json::array();
  for (const BenchMesh& bm : bench_meshes(args, n)) {
    std::vector<glm::dvec2> reference;
    for (const Variant& variant : variants) {
      if (args.has("solver")) {
        // --solver a,b,...: variant names (umfpack-amd, amg, ...) or solver names (umfpack: both orderings).
        bool wanted = false;
        std::stringstream list(*args.value("solver"));
        for (std::string token; std::getline(list, token, ',');)
          wanted =
              wanted || token == variant.name ||
              (token.find('-') == std::string::npos && pipeline::parse_param_solver(token) == variant.solver);
        if (!wanted) continue;
      }
      param::ParameterizeOptions o;
      o.solver = variant.solver;
      o.ordering = variant.ordering;
      std::vector<double> ms, cpu;
      param::Parameterization p;
      for (int r = 0; r < runs; ++r) {
        const double c0 = thread_cpu_ms();
        StageTimes times;
        p = param::parameterize(bm.mesh, o, &times);
        cpu.push_back(thread_cpu_ms() - c0);
        ms.push_back(times.ms("parameterize"));
      }
      double diff = 0.0;
      if (reference.empty()) reference = p.uv;
      for (size_t v = 0; v < p.uv.size(); ++v) diff = std::max(diff, glm::length(p.uv[v] - reference[v]));
      nlohmann::json row = {{"mesh", bm.name},
                            {"vertices", bm.mesh.positions.size()},
                            {"solver", variant.name},
                            {"median_ms", median(ms)},
                            {"median_cpu_ms", median(cpu)},
                            {"runs", runs},
                            {"openblas_threads", blas_threads ? blas_threads : "default"},
                            {"flipped", p.flipped},
                            {"residual", p.residual},
                            {"iterations", p.solver_iterations},
                            {"solved_by", to_string(p.solver)},
                            {"fell_back", p.solver_fell_back},
                            {"max_uv_difference_to_first", diff}};
      if (!args.flag("quiet"))
        std::fprintf(
            stderr,
            "param %-12s %8zu V %-12s %9.1f ms (cpu %9.1f ms)  flipped %d  residual %.1e  diff %.1e%s%s\n",
            bm.name.c_str(), bm.mesh.positions.size(), variant.name, median(ms), median(cpu), p.flipped,
            p.residual, diff,
            p.solver_iterations ? ("  iterations " + std::to_string(p.solver_iterations)).c_str() : "",
            p.solver_fell_back ? "  (fell back to UMFPACK)" : "");
      results.push_back(row);
    }
  }
  nlohmann::json out = {{"stage", "param"}, {"results", results}};
  if (args.flag("json")) print_json(out.dump());
  return 0;
}

const BenchRegistrar bench_param_registrar(
    {"param",
     "mean-value parameterization: UMFPACK (AMD, nested dissection) vs AMG-preconditioned GMRES vs "
     "Eigen SparseLU",
     bench_param});

}  // namespace
}  // namespace meshwave::cli
