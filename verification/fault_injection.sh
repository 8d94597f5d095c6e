#!/usr/bin/env bash
# The studies can fail, and only those that should: runs the whole quick set as one mutant of a
# mutants build (common/mutants.hpp; -DMULTIGRAIN_MUTANTS=ON) and checks that exactly the
# studies that should catch the fault fail and every other study passes. (mutation_test.sh, in
# CI, shows every mutant killed; this, label long, shows that the kill is specific.)
# Usage: fault_injection.sh kernel-norm|dust-rate|drag-rate [BUILD_DIR]
set -euo pipefail
fault=${1:?usage: fault_injection.sh kernel-norm|dust-rate|drag-rate [BUILD_DIR]}
src=$(cd "$(dirname "$0")/.." && pwd)
build=${2:-$src/build-fault-$fault}
# The studies each fault must fail, and why:
case $fault in
  # Densities 2 % high: every density against its exact value (shock tube, column); the drag
  # rates K/(rho_g rho_d) are 2 % off, so the dust boxes relax at the wrong rate (the dt-order
  # study sees a floor) and the wave at K = 1 to 100 departs from its exact solution. The
  # isothermal sound waves' dynamics pass (a uniformly rescaled kernel cancels in the force), but
  # the density offset their comparison removes no longer equals the brute-force lattice sum
  # (2e-2 against a 1e-6 bound). Fixed-particle diffusion passes (its rate is
  # m F (P_a - P_b)/(rho_a rho_b) with P ~ rho: the factor cancels).
  # Measured (mutants build at 4d62236's registry): also the drag-law boxes, the mc wave's order
  # (1.7, implicit), the one-fluid shock's densities (1.9 % against 2 %, within 10 % of the bound
  # with no reason), and the settling fronts of 1D (1.6 %, 1.3 % at 800) and 3D-limited (1.4 %).
  kernel-norm) expected="soundwave-1d-order2 soundwave-3d-close sod-order1 settling-gas-equilibrium-3d settling-gas-equilibrium-1d dustybox-phantom dustybox-three-phase dustybox-three-phase-dt-order2 dustybox-drag-laws dustywave-twofluid-reconstruct dustywave-twofluid-drag-strength dustyshock-onefluid settling-1d settling-1d-limited settling-1d-800 settling-3d-limited dustyshock-steady stress-twofluid-dustybox" ;;
  # The one-fluid dust diffuses (and settles) at half the rate: diffusion against Barenblatt,
  # the TVA wave, the settling fronts (1D and 3D); equal sub-species still agree with each other
  # (both halved). The adiabatic wave at K = 100 and the shock at K = 1000 are too near perfect
  # coupling to notice. Measured (mutants build at 6e0716b's registry, every front now checked):
  # also the eps-variable diffusion beside Phantom (L2 3.2e-3 against 3.2e-4) and every settling
  # column, the limited ones included (fronts 21-29 % off against 1 %).
  dust-rate) expected="diffusion-1d diffusion-3d-phantom diffusion-3d-phantom-eps diffusion-3d-order dustywave-onefluid-tva settling-1d settling-1d-limited settling-1d-800 settling-3d settling-3d-limited" ;;
  # Two-fluid drag at half K: the boxes relax at half the rate and the wave at K = 1 to 100
  # departs from its exact solution. Near perfect coupling (K = 1000: the Fig. 5 tube) the
  # solution hardly depends on K, so that study passes; the steady finite-drag shock does not
  # (every check fails: v_d1 L1 0.154 against 0.01), nor the stress matrix's boxes.
  # Measured on the new studies (mutants build at 8efea18): kernel-norm and drag-k also fail
  # dustyshock-steady and stress-twofluid-dustybox; dust-rate fails none of them.
  # Measured (mutants build, as drag-k): also the drag-law box (law K), the mc wave's order (0.99
  # and 0.84: K = 1000 at 25 to 400 per wavelength is not yet perfectly coupled) and the Phantom
  # fixture's 3D wave (v_g L1 9.0e-7 against 1e-6).
  drag-rate) expected="dustybox-phantom dustybox-three-phase dustybox-three-phase-dt-order2 dustybox-drag-laws dustywave-twofluid-reconstruct dustywave-twofluid-drag-strength dustywave-twofluid-phantom-fixture dustyshock-steady stress-twofluid-dustybox" ;;
  *) echo "fault_injection.sh: unknown fault '$fault' (kernel-norm, dust-rate, drag-rate)" >&2; exit 2 ;;
esac
# The mutant of each fault (drag-rate is the constant-K law's).
case $fault in
  drag-rate) mutant=drag-k ;;
  *) mutant=$fault ;;
esac
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMULTIGRAIN_MUTANTS=ON > /dev/null 2>&1
cmake --build "$build" --target multigrain -j2 > /dev/null
json="$build/verify-$fault.json"
MULTIGRAIN_MUTANT=$mutant "$build/bin/multigrain" verify --set quick --json "$json" \
  > "$build/verify-$fault.txt" 2> /dev/null || true
failed=$(/usr/bin/python3 -c 'import json, sys
print(" ".join(s["name"] for s in json.load(open(sys.argv[1]))["studies"] if not s["passed"]))' "$json")
sort_words() { tr ' ' '\n' | sed '/^$/d' | sort; }
if [ "$(echo "$failed" | sort_words)" != "$(echo "$expected" | sort_words)" ]; then
  echo "fault $fault: failed studies: ${failed:-none}" >&2
  echo "fault $fault: expected:       $expected" >&2
  exit 1
fi
echo "fault $fault: the expected studies failed (${failed}); every other study passed"
