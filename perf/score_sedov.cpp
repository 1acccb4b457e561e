// Scores any code's 3D Sedov snapshot (GADGET/SWIFT layout) with ksph's own
// Sedov analysis (scene/generators/blasts.hpp: the binned L1 of rho against
// the Sedov-Taylor solution, the shock radius, the peak density), using the
// densities the file holds: so SWIFT's output is scored exactly as ksph's runs
// are (perf/run_sedov_swift.sh). Prints one JSON object.
//
//   score_sedov SNAPSHOT [gamma=5/3] [energy=1] [rho0=1]
#include <Kokkos_Core.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/particle_file.hpp"
#include "scene/generators/blasts.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: score_sedov SNAPSHOT [gamma] [energy] [rho0]\n");
    return 2;
  }
  const double gamma = argc > 2 ? std::atof(argv[2]) : 5.0 / 3.0;
  const double energy = argc > 3 ? std::atof(argv[3]) : 1.0;
  const double rho0 = argc > 4 ? std::atof(argv[4]) : 1.0;
  try {
    ksph::ParticleFile f(argv[1]);
    const auto& hd = f.header();
    if (!hd.box_size) f.fail("no BoxSize");
    ksph::HostState<3> st;
    st.time = hd.time;
    for (int d = 0; d < 3; ++d) st.box.lo[d] = hd.origin[d], st.box.extent[d] = (*hd.box_size)[d];
    std::vector<double> x, rho;
    f.read_rows("Coordinates", 0, hd.count, x);
    f.read_rows(f.has("Density") ? "Density" : "Densities", 0, hd.count, rho);  // ksph's name, SWIFT's
    for (int d = 0; d < 3; ++d) {
      st.x[d].resize(hd.count);
      for (std::size_t i = 0; i < hd.count; ++i) st.x[d][i] = x[3 * i + d];
    }
    st.rho = rho;
    ksph::SceneDoc doc = ksph::SceneDoc::from_string(
        "[initial]\nrho = " + std::to_string(rho0) + "\nenergy = " + std::to_string(energy) + "\n",
        "(score)");
    ksph::Scene scene;
    scene.physics.gamma = gamma;
    const auto r = ksph::analyze_sedov<3>(doc, scene, st);
    std::printf("{\"time\": %.10g, \"particles\": %zu", st.time, hd.count);
    for (const auto& [k, v] : r.errors) std::printf(", \"%s\": %.10g", k.c_str(), v);
    std::printf("}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "score_sedov: %s\n", e.what());
    return 1;
  }
  return 0;
}
