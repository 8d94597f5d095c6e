// The SPH solver for one dimension and kernel: it owns a particle set, the box and the passes a
// scene's physics asks for, and only orders them (see solver/README.md for the picture):
//
//   neighbours -> density -> [gradients] -> [dust_state] -> eos -> [force] -> [gravity] -> [dust]
//
// and the integrator: leapfrog for moving particles, Heun for fixed ones. A pass the physics
// does not ask for is never constructed, so never entered. The time step is the minimum of the
// bounds returned by the passes that ran (and the integrator's force condition).
#pragma once

#include <omp.h>

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/dust_variables.hpp"
#include "multigrain/solver/integrate/heun.hpp"
#include "multigrain/solver/integrate/leapfrog.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/passes/density_pass.hpp"
#include "multigrain/solver/passes/eos_pass.hpp"
#include "multigrain/solver/passes/force_pass.hpp"
#include "multigrain/solver/passes/gradient_pass.hpp"
#include "multigrain/solver/passes/gravity_pass.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"
#include "multigrain/solver/passes/one_fluid_dust_pass.hpp"
#include "multigrain/solver/passes/one_fluid_state_pass.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"
#include "multigrain/solver/two_fluid.hpp"

namespace multigrain::solver {

/// Throws std::logic_error if a pass reads the output ("<pass>.<name>") of a pass that runs
/// later in `order` (reads of passes absent from the order are optional inputs).
void check_pass_order(const std::vector<PassInfo>& order);

/// Registers on `set` the evolved fields `physics` needs (u for adiabatic gas, theta_j for
/// one-fluid dust) and sizes them; existing fields are kept.
template <int Dim>
void register_fields(const Physics& physics, ParticleSet<Dim>& set) {
  if (physics.adiabatic() && !set.find(kThermalEnergy)) set.add_field(kThermalEnergy, 1);
  const std::string_view dust_field =
      physics.one_fluid() ? dust_variable::field_name(physics.one_fluid()->variable) : kDustTheta;
  if (const std::size_t ns = physics.dust_species(); ns > 0 && !set.find(dust_field))
    set.add_field(dust_field, ns);
  // theta_j = asin sqrt(eps_j) >= 0. The rate of eq. 41 does not vanish at theta = 0 (a particle
  // the dust leaves is emptied in finite time), so a step may carry theta below zero; there the
  // signed sin theta of eq. 41 reverses every pair flux of the particle: it draws dust from its
  // neighbours against the pressure gradient, its eps grows and its pressure falls, a runaway
  // (seen in 3D settling: eps = 0.16 at one particle among neighbours at 0.01, then theta at
  // -0.5). Held at zero, the emptied particle stays empty. S and s alike (dust_variables.hpp);
  // eps itself is kept >= 0 by its positivity bound with fixed particles (Heun); the floor
  // catches what the leapfrog, whose first half-kick reuses a lagged rate, may overshoot.
  if (Field* theta = set.find(dust_field)) theta->lower_bound = 0.0;
}

template <int Dim, class Shape>
class Solver {
 public:
  using K = Kernel<Shape, Dim>;

  /// `particles` (the gas, or the mixture) must carry the fields of register_fields(physics,
  /// ...), filled; `dust` holds one particle set per phase of a two-fluid run.
  Solver(Physics physics, Box<Dim> box, ParticleSet<Dim> particles,
         std::vector<ParticleSet<Dim>> dust = {})
      : phys_(std::move(physics)),
        box_(box),
        p_(std::move(particles)),
        neighbours_(K::radius, phys_.neighbour_skin, phys_.neighbour_core_skin),
        density_(phys_.hfact > 0 ? phys_.hfact : Shape::default_hfact, phys_.h_tolerance,
                 phys_.h_max_iterations),
        eos_(phys_.gas, phys_.one_fluid() && phys_.one_fluid()->viscosity_gas_fraction),
        leapfrog_(phys_.force_factor) {
    phys_.validate();
    if (const auto* two = std::get_if<TwoFluid>(&phys_.dust)) {
      if (phys_.fixed_particles)
        throw std::invalid_argument("two-fluid dust needs moving particles");
      two_fluid_.emplace(phys_, *two, std::move(dust), density_.hfact());
      if (two->reconstruct != Reconstruction::kOff) gradients_.emplace();
    } else if (!dust.empty()) {
      throw std::invalid_argument("dust particle sets given, but the physics is not two-fluid");
    }
    if (phys_.threads > 0) omp_set_num_threads(phys_.threads);
    const std::size_t species = phys_.dust_species();
    const auto dust_field = dust_variable::find(p_);
    const std::size_t carried = dust_field ? dust_field->first->components : 0;
    if (dust_field && phys_.one_fluid() && dust_field->second != phys_.one_fluid()->variable)
      throw std::invalid_argument(
          "particles carry the dust variable '" +
          std::string(dust_variable::field_name(dust_field->second)) + "', the physics asks for '" +
          std::string(dust_variable::field_name(phys_.one_fluid()->variable)) + "'");
    if (carried != species)
      throw std::invalid_argument("particles carry " + std::to_string(carried) +
                                  " dust species, the physics asks for " + std::to_string(species));
    if (phys_.adiabatic() && !p_.find(kThermalEnergy))
      throw std::invalid_argument("adiabatic gas needs initial thermal energies u");
    for (const auto& f : p_.fields)
      if (f.value.size() != p_.size() * f.components || f.rate.size() != f.value.size())
        throw std::invalid_argument("field '" + f.name + "' is not sized for the particles");
    if (phys_.velocity_gradients) gradients_.emplace();
    if (const OneFluid* one = phys_.one_fluid()) {
      dust_state_.emplace(*one, phys_.dust_mass_tolerance, phys_.theta_margin, phys_.gas);
      const double span =
          phys_.fixed_particles ? Heun<Dim>::kFirstOrderSpan : Leapfrog<Dim>::kFirstOrderSpan;
      dust_.emplace(phys_.gas, phys_.dust_factor, span, !phys_.fixed_particles,
                    one->energy_flux_enthalpy, one->normalise_moment, one->variable,
                    one->dust_flux);
    }
    if (!phys_.fixed_particles) force_.emplace(phys_);
    if (phys_.gravity && !phys_.fixed_particles) gravity_.emplace(*phys_.gravity);
    check_pass_order(pass_order());
  }

  ParticleSet<Dim>& particles() { return p_; }
  const ParticleSet<Dim>& particles() const { return p_; }
  const Box<Dim>& box() const { return box_; }
  const NeighbourList& neighbours() const { return neighbours_.list(); }
  const Physics& physics() const { return phys_; }
  PassTimer& timer() { return timer_; }
  double hfact() const { return density_.hfact(); }
  /// Kernel sums of the last density pass (see DensityPass::sums).
  long density_sums() const { return density_.sums(); }
  /// Kernel sums of every density pass of this solver (the gas or mixture set).
  long density_sums_total() const { return density_.total_sums(); }
  double time() const { return t_; }
  long steps() const { return steps_; }
  [[nodiscard]] long neighbour_builds() const { return neighbours_.builds(); }
  /// Whether the last density pass left the pair loops to the list's core.
  [[nodiscard]] bool core_only() const { return neighbours_.core_only(); }
  /// The gradients of the last gradient pass (physics.velocity_gradients only).
  [[nodiscard]] const double* velocity_gradient(std::size_t a) const { return gradients_->of(a); }
  /// The dust phases of a two-fluid run (empty otherwise).
  [[nodiscard]] std::size_t dust_phases() const {
    return two_fluid_ ? two_fluid_->phases().size() : 0;
  }
  [[nodiscard]] const ParticleSet<Dim>& dust_phase(std::size_t j) const {
    return two_fluid_->phases()[j].set;
  }
  [[nodiscard]] long cross_builds() const { return two_fluid_ ? two_fluid_->cross_builds() : 0; }
  /// The time-step bound of every pass that ran in the last evaluation, by pass name.
  [[nodiscard]] const std::map<std::string, double>& bounds() const { return bounds_; }

  /// The passes this solver runs, in order, with what each reads and writes.
  [[nodiscard]] std::vector<PassInfo> pass_order() const {
    std::vector<PassInfo> order{NeighbourPass<Dim>::info(), DensityPass<Dim, Shape>::info()};
    if (gradients_) order.push_back(GradientPass<Dim, Shape>::info());
    if (dust_state_) order.push_back(OneFluidStatePass<Dim>::info());
    order.push_back(EosPass<Dim, Shape>::info());
    if (force_) order.push_back(ForcePass<Dim, Shape>::info());
    if (gravity_) order.push_back(GravityPass<Dim>::info());
    if (two_fluid_) order.push_back(DragPass<Dim, Shape>::info());
    if (dust_) order.push_back(OneFluidDustPass<Dim, Shape>::info());
    return order;
  }

  // ---- the passes, one call each (also for benchmarks and tests) ---------------------------

  void build_neighbours_pass() { neighbours_.build(p_, box_, timer_); }
  void density_pass() { bounds_["density"] = density_.run(p_, box_, neighbours_, timer_); }
  /// accepted: see OneFluidStatePass::run.
  void eos_pass(bool accepted = true) {
    if (dust_state_) bounds_["dust_state"] = dust_state_->run(p_, accepted, timer_);
    bounds_["eos"] = eos_.run(p_, dust_state_ ? dust_state_->eps.data() : nullptr, timer_);
  }
  void force_pass() {
    if (force_) bounds_["force"] = force_->run(p_, box_, neighbours_, eos_, timer_);
    if (gravity_) bounds_["gravity"] = gravity_->run(p_, timer_);
  }
  void dust_pass() {
    if (dust_) bounds_["dust"] = dust_->run(p_, box_, neighbours_, eos_, *dust_state_, timer_);
  }

  /// Global time step: the minimum of the bounds of the passes that ran, and the integrator's
  /// force condition for moving particles.
  [[nodiscard]] double timestep() const { return timestep_limit().first; }

  /// The time step and what set it: a pass's bound by the pass's name ("force": Courant and
  /// viscosity; "dust", "drag", ...), "acceleration" (the leapfrog's force condition) or
  /// "dust phases" (their accelerations).
  [[nodiscard]] std::pair<double, std::string> timestep_limit() const {
    std::pair<double, std::string> limit{kNoBound, "none"};
    const auto consider = [&](double dt, const std::string& name) {
      if (dt < limit.first) limit = {dt, name};
    };
    if (!phys_.fixed_particles) consider(leapfrog_.bound(p_), "acceleration");
    if (two_fluid_) consider(two_fluid_->bound(), "dust phases");
    for (const auto& [name, bound] : bounds_) consider(bound, name);
    return limit;
  }

  /// Sets the one-fluid dust variables of every particle from its dust fractions, eps[j][i] of
  /// species j for the particle of original index i (total below 1). S_j = sqrt(eps_j rho) needs
  /// the summation density, so for it the list is built and the density pass run first.
  void set_dust_fractions(const std::vector<std::vector<double>>& eps) {
    const OneFluid* one = phys_.one_fluid();
    if (!one) return;
    if (one->variable == DustVariable::kSqrtEpsRho) {
      build_neighbours_pass();
      density_pass();
    }
    Field& field = p_.field(dust_variable::field_name(one->variable));
    const std::size_t ns = field.components;
    std::vector<double> e(ns);
    for (std::size_t a = 0; a < p_.size(); ++a) {
      for (std::size_t j = 0; j < ns; ++j) e[j] = eps[j][p_.id[a]];
      dust_variable::from_fractions(one->variable, e.data(), ns, p_.rho[a], field.of(a));
    }
  }

  /// Builds the list and evaluates every derivative at the initial state.
  void initialise() {
    build_neighbours_pass();
    if (two_fluid_) two_fluid_->build(box_, timer_);
    evaluate();
  }

  /// One step of size dt. A runtime failure of a pass is reported with the time it happened.
  /// `complete` false (implicit two-fluid drag): the step's last relaxation is left to be
  /// done with the next step's first (DragPass::relax_around_kick: one relaxation where there
  /// were two), so the velocities lack the drag of the last half-step until the next step or
  /// synchronise(); read the state only after a synchronised step.
  void step(double dt, bool complete = true) {
    try {
      if (phys_.fixed_particles) {
        heun_.step(
            p_, dt, [this](bool accepted) { evaluate_fields(accepted); }, timer_);
      } else {
        // Two-fluid with implicit drag: each half-kick of the kick-drift-kick is relaxed by drag
        // over dt/2 with its acceleration (see DragPass::relax): the first before it, the second
        // after (second order; stable for any dt/t_s; the terminal drift when drag is stiff).
        const bool split = two_fluid_ && two_fluid_->implicit();
        if (split) {
          two_fluid_->relax(drag_gas(), box_, deferred_relax_, 0.5 * dt, timer_);
          deferred_relax_ = 0.0;
        }
        leapfrog_.drift(p_, neighbours_, dt, timer_);
        if (two_fluid_) two_fluid_->drift(p_, dt, timer_);
        if (split) two_fluid_->predict(drag_gas());
        neighbours_.update(p_, box_, timer_);
        leapfrog_.stash(p_, timer_);
        if (two_fluid_) two_fluid_->update_neighbours(box_, timer_);
        evaluate();
        leapfrog_.kick(p_, dt, timer_);
        if (two_fluid_) two_fluid_->kick(dt, timer_);
        if (split) {
          deferred_relax_ = 0.5 * dt;
          if (complete) synchronise();
        }
      }
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + " (in the step from t = " +
                               std::to_string(t_) + " to " + std::to_string(t_ + dt) + ")");
    }
    t_ += dt;
    ++steps_;
  }

  /// A checkpoint, in two halves so that the checkpoint is taken between them, put in a form
  /// that depends only on what a snapshot with restart data holds, so that resume() from that
  /// snapshot continues bit for bit as this run does. prepare_checkpoint() completes the drag
  /// relaxation and puts every set back in its original order (the state a checkpoint holds);
  /// refresh() builds the lists afresh and re-evaluates the derived state (densities, sound
  /// speeds, gradients, prepared drag), keeping the accelerations, field rates and time-step
  /// bounds of the step's own evaluation (the leapfrog's next half-kick uses them).
  void prepare_checkpoint() {
    synchronise();
    restore_original_order(p_);
    if (two_fluid_)
      for (auto& ph : two_fluid_->phases()) restore_original_order(ph.set);
  }
  void refresh() {
    build_neighbours_pass();
    if (two_fluid_) two_fluid_->build(box_, timer_);
    const auto keep = [](const ParticleSet<Dim>& set) {
      std::pair<std::array<std::vector<double>, Dim>, std::vector<std::vector<double>>> k;
      k.first = set.a;
      for (const auto& f : set.fields) k.second.push_back(f.rate);
      return k;
    };
    const auto put_back = [](ParticleSet<Dim>& set, const auto& k) {
      set.a = k.first;
      for (std::size_t f = 0; f < set.fields.size(); ++f) set.fields[f].rate = k.second[f];
    };
    const auto gas = keep(p_);
    std::vector<decltype(keep(p_))> phases;
    if (two_fluid_)
      for (const auto& ph : two_fluid_->phases()) phases.push_back(keep(ph.set));
    const auto bounds = bounds_;
    evaluate();
    put_back(p_, gas);
    if (two_fluid_)
      for (std::size_t j = 0; j < phases.size(); ++j)
        put_back(two_fluid_->phases()[j].set, phases[j]);
    bounds_ = bounds;
  }

  /// Continues a checkpointed run: the particles (original order) carry the checkpoint's
  /// positions, velocities, h, fields, accelerations and field rates; this restores the time,
  /// the step count, the bounds and the dust-mass reference, then refreshes as the
  /// checkpointed run did.
  void resume(double t, long steps, std::map<std::string, double> bounds,
              std::vector<double> dust_initial_mass) {
    t_ = t;
    steps_ = steps;
    bounds_ = std::move(bounds);
    if (dust_state_) dust_state_->set_initial_mass(std::move(dust_initial_mass));
    refresh();
  }

  /// The one-fluid dust-mass reference (restart data; empty without one-fluid dust).
  [[nodiscard]] std::vector<double> dust_initial_mass() const {
    return dust_state_ ? dust_state_->initial_mass() : std::vector<double>{};
  }

  /// Completes a step taken with `complete` false: its last drag relaxation.
  void synchronise() {
    if (deferred_relax_ == 0.0) return;
    two_fluid_->relax(drag_gas(), box_, deferred_relax_, 0.0, timer_);
    deferred_relax_ = 0.0;
  }

 private:
  static void restore_original_order(ParticleSet<Dim>& set) {
    std::vector<std::uint32_t> perm(set.size());
    for (std::size_t a = 0; a < set.size(); ++a) perm[set.id[a]] = static_cast<std::uint32_t>(a);
    permute(set, perm);
  }
  /// Every derivative pass at the current positions, velocities and fields (the list exists).
  /// The leapfrog evaluates only at its predicted state, which differs from the kept one by
  /// O(dt^2): its dust-mass check is made there.
  void evaluate() {
    density_pass();
    if (gradients_) bounds_["gradients"] = gradients_->run(p_, box_, neighbours_, timer_);
    if (two_fluid_) two_fluid_->evaluate_phases(p_, neighbours_, box_, timer_);
    eos_pass();
    force_pass();
    if (two_fluid_) bounds_["drag"] = two_fluid_->forces(drag_gas(), box_, timer_);
    dust_pass();
  }
  /// The gas as the drag pass sees it: its energy, and the velocity gradients (for the
  /// reconstruction) and sound speeds of the last evaluation.
  typename DragPass<Dim, Shape>::Gas drag_gas() {
    return {&p_, p_.find(kThermalEnergy), gradients_ ? gradients_->of(0) : nullptr,
            eos_.cs.data()};
  }
  /// The passes that refill the first-order fields' rates of fixed particles.
  void evaluate_fields(bool accepted) {
    eos_pass(accepted);
    dust_pass();
  }

  Physics phys_;
  Box<Dim> box_;
  ParticleSet<Dim> p_;
  PassTimer timer_;
  double t_ = 0.0;
  long steps_ = 0;
  double deferred_relax_ = 0.0;  // the last step's relaxation after its kick, not yet done
  std::map<std::string, double> bounds_;
  // The passes, in their order; optional ones exist only when the physics asks for them.
  NeighbourPass<Dim> neighbours_;
  DensityPass<Dim, Shape> density_;
  std::optional<GradientPass<Dim, Shape>> gradients_;
  std::optional<OneFluidStatePass<Dim>> dust_state_;
  EosPass<Dim, Shape> eos_;
  std::optional<ForcePass<Dim, Shape>> force_;
  std::optional<GravityPass<Dim>> gravity_;
  std::optional<OneFluidDustPass<Dim, Shape>> dust_;
  std::optional<TwoFluidPhases<Dim, Shape>> two_fluid_;  // dust phases, cross lists, drag
  // The integrators.
  Leapfrog<Dim> leapfrog_;
  Heun<Dim> heun_;
};

}  // namespace multigrain::solver
