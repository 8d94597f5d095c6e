// The settling scene's reference: the analytic mixture column (analytic::SettlingMixtureColumn)
// advanced to each snapshot's time, shared by the comparison and the diagnostics.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>

#include "multigrain/analytic/settling.hpp"

namespace multigrain::scenes::detail {

/// The reference column at a snapshot's time: `compare` and `extra_results` both need it at
/// every output and at the end. Outputs come in time order, so each is the previous one
/// advanced (on a copy: a caller may still hold the previous time's column).
class ReferenceAt {
 public:
  ReferenceAt(const analytic::SettlingDisc& disc, std::size_t cells) {
    analytic::SettlingColumnSetup setup;
    setup.disc = disc;
    setup.nz = cells;
    initial_ = std::make_shared<const analytic::SettlingMixtureColumn>(setup);
    column_ = initial_;
    stop_column_ = initial_;
  }
  /// The reference is advanced through the output times k `every` / `omega` (s; `every` in
  /// code units, as the run's output times) in order, whichever of them were asked for: the
  /// column at t is then the same bits whatever was asked before (a restart asks for fewer).
  void stop_every(double every, double omega) {
    every_ = every;
    omega_ = omega;
  }
  /// The column advanced to t (s).
  std::shared_ptr<const analytic::SettlingMixtureColumn> at(double t) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (column_->time() == t) return column_;
    // The last output time at or before t, reached output time by output time from t = 0.
    long stop = 0;
    while (every_ > 0 && double(stop + 1) * every_ / omega_ <= t) ++stop;
    if (stop < stop_index_) {
      stop_index_ = 0;
      stop_column_ = initial_;
    }
    while (stop_index_ < stop) {
      auto next = std::make_shared<analytic::SettlingMixtureColumn>(*stop_column_);
      ++stop_index_;
      next->advance(double(stop_index_) * every_ / omega_);
      stop_column_ = std::move(next);
    }
    if (stop_column_->time() == t) {
      column_ = stop_column_;
    } else {
      auto column = std::make_shared<analytic::SettlingMixtureColumn>(*stop_column_);
      column->advance(t);
      column_ = std::move(column);
    }
    return column_;
  }
  /// The column at t = 0 (the mixture's equilibrium).
  [[nodiscard]] const analytic::SettlingMixtureColumn& initial() const { return *initial_; }

 private:
  std::mutex mutex_;
  std::shared_ptr<const analytic::SettlingMixtureColumn> initial_, column_, stop_column_;
  long stop_index_ = 0;
  double every_ = 0.0, omega_ = 1.0;
};

}  // namespace multigrain::scenes::detail
