// The scenes by name.
#include "scene_support.hpp"

namespace multigrain::scenes {

using namespace detail;

const std::vector<SceneInfo>& scenes() {
  static const std::vector<SceneInfo> all = {
      {"soundwave", "linear gas sound wave, periodic (1D or 3D); error against the exact wave",
       soundwave_params(), soundwave},
      {"sod", "Sod shock tube (1D, adiabatic, periodic pair of tubes); error against exact Riemann",
       sod_params(), sod},
      {"settling-gas",
       "hydrostatic gas column in vertical gravity (open z); must stay in equilibrium",
       settling_gas_params(), settling_gas},
      {"diffusion", "one-fluid dust diffusion, fixed particles (1D-3D); error against Barenblatt",
       diffusion_params(), diffusion},
      {"dustybox",
       "two-fluid uniform gas + dust phases relaxing by drag (1D/3D); error against exp(Mt)",
       dustybox_params(), dustybox},
      {"dustywave",
       "linear sound wave in gas + dust phases (1D, 3D slab; two-fluid, or one-fluid mixture "
       "particles); error against the exact N-species solution",
       dustywave_params(), dustywave},
      {"dustyshock",
       "shock tube with dust, dust-to-gas ratio 1 (1D; two-fluid, or one-fluid mixture "
       "particles); error against the perfectly coupled Riemann solution",
       dustyshock_params(), dustyshock},
      {"dustyshock-steady",
       "steady finite-drag J-shock grown from colliding streams, N dust phases (1D, two-fluid); "
       "error against the steady shock structure (dustyshock-drag)",
       dustyshock_steady_params(), dustyshock_steady},
      {"settling",
       "one-fluid dust settling in a disc column, N grain sizes, Epstein drag (1D/3D); errors "
       "of eps_j and rho_d,j against the multi-species TVA column, fronts against its fronts "
       "(and the single-grain ODE's)",
       settling_params(), settling},
  };
  return all;
}

const SceneInfo& find_scene(const std::string& name) {
  return find_by_name(scenes(), name, "scene");
}

SceneSetup build_scene(const std::string& name, const std::map<std::string, std::string>& params) {
  const SceneInfo& scene = find_scene(name);
  return scene.build(ParamValues::parse(scene.params, params));
}

}  // namespace multigrain::scenes
