// The catalogue of mutants and, in a mutants build, the one this process runs as.
#include "multigrain/common/mutants.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace multigrain::mutants {

const std::vector<Mutant>& catalogue() {
  static const std::vector<Mutant> all = {
      {"kernel-norm", "the kernel's normalisation 2 % high"},
      {"kernel-gradient", "the kernel gradient's factor 10 % low (forces and gradients)"},
      {"drag-k", "two-fluid drag coefficient K halved"},
      {"drag-ts", "two-fluid drag with a given t_s: the rate halved"},
      {"drag-tau", "two-fluid drag with a given tau: the rate halved"},
      {"drag-epstein", "Epstein drag: the rate halved"},
      {"drag-kwok", "Kwok's supersonic correction four times too strong"},
      {"reconstruct-slope", "velocity reconstruction: the slope halved (linear and mc)"},
      {"limiter-off", "velocity reconstruction: mc unlimited (linear in its place)"},
      {"dust-rate", "one-fluid dust-diffusion rate halved (every dust variable)"},
      {"backreaction-sum",
       "one-fluid backreaction: sum_k eps_k tau_k of t~_s,j taken over the first species only"},
      {"dust-transform", "theta -> eps: sqrt(eps) = sin(theta) 1 % high"},
      {"eos", "the gas pressure 10 % high (isothermal and adiabatic)"},
      {"viscosity", "artificial viscosity alpha and beta a quarter of their values"},
      {"second-stage", "the leapfrog's second half-kick left out"},
      {"reference-dustywave", "the exact DUSTYWAVE with its drag coefficients 5 % high"},
      {"reference-settling", "the exact settling with its stopping times 5 % long"},
  };
  return all;
}

namespace {

std::string read_current() {
#if defined(MULTIGRAIN_MUTANTS)
  const char* env = std::getenv("MULTIGRAIN_MUTANT");
  if (!env || !*env) return "";
  const std::string name = env;
  const auto& all = catalogue();
  if (std::none_of(all.begin(), all.end(), [&](const Mutant& m) { return m.name == name; })) {
    std::fprintf(stderr,
                 "multigrain: error: environment MULTIGRAIN_MUTANT: '%s' is not a mutant (see "
                 "common/src/mutants.cpp for the list)\n",
                 name.c_str());
    std::exit(2);
  }
  std::fprintf(stderr, "multigrain: warning: running as mutant '%s': results are WRONG on purpose\n",
               name.c_str());
  return name;
#else
  return "";
#endif
}

}  // namespace

std::string_view current() {
  static const std::string name = read_current();
  return name;
}

#if defined(MULTIGRAIN_MUTANTS)
bool active(std::string_view name) { return current() == name; }
#endif

}  // namespace multigrain::mutants
