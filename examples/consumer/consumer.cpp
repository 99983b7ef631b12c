// consumer IN OUT: loads the disc IN, smooths its details (the filter preset
// smooth-details=2, docs/FILTERS.md) and writes OUT, through the installed
// libmeshwave (find_package(meshwave), <meshwave/meshwave.h>). Prints the
// largest vertex move; exit 1 with meshwave's one-line message on bad input.
#include <meshwave/meshwave.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer IN OUT\n");
    return 2;
  }
  try {
    const meshwave::api::Asset asset = meshwave::api::load_asset(argv[1]);
    meshwave::api::EditSession session(asset);  // its only mesh; N = 256, adaptive sampling, on the GPU
    const std::vector<meshwave::api::Vec3> before = session.positions();
    const std::vector<meshwave::api::Vec3> after = session.filter("smooth-details=2");
    session.save(argv[2], after);
    double largest = 0;
    for (std::size_t i = 0; i < before.size(); ++i)
      for (int k = 0; k < 3; ++k) largest = std::max(largest, std::abs(after[i][k] - before[i][k]));
    std::printf("consumer: meshwave %s, %zu vertices, largest move %.6g, wrote %s\n",
                meshwave::api::version(), after.size(), largest, argv[2]);
    return 0;
  } catch (const meshwave::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
