// Typed, range-checked parameters shared by analytic problems and solver scenes.
// Every parameter has a default, a unit, an allowed range and a help line; bad values are
// rejected with a ParameterError that names the parameter and the allowed range.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace multigrain {

/// Thrown for any invalid user input; the message names the parameter and what is allowed.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class ParamKind { kNumber, kList, kChoice };

/// Description of one parameter. Ranges are [lo, hi] with optional open ends.
struct ParamSpec {
  std::string name;  // without leading dashes, e.g. "K"
  ParamKind kind = ParamKind::kNumber;
  std::string default_value;  // text form, e.g. "1000", "1,1", "isothermal"
  std::string unit;           // "" for dimensionless
  std::string help;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool integer = false;
  std::vector<std::string> choices;  // for kChoice
  /// For kList: the most values a list may hold, checked before a start:stop:count is expanded.
  /// Every list parameter is per species or per phase, and the solver takes at most 100 of each.
  std::size_t max_values = kMaxListValues;
  static constexpr std::size_t kMaxListValues = 100;

  /// "(0, inf)", "[1, 10]", "{isothermal, adiabatic}", with "integer" where relevant.
  [[nodiscard]] std::string range_text() const;
  /// "unit; default V; allowed R" line for --help.
  [[nodiscard]] std::string describe() const;
};

// Small builders so parameter tables read as one line each.
ParamSpec number(std::string name, std::string default_value, std::string unit, std::string help,
                 double lo, double hi, bool lo_open = false, bool hi_open = false);
ParamSpec positive(std::string name, std::string default_value, std::string unit, std::string help);
ParamSpec non_negative(std::string name, std::string default_value, std::string unit,
                       std::string help);
ParamSpec integer(std::string name, std::string default_value, std::string help, long lo, long hi);
ParamSpec list(ParamSpec spec);  // turns a number spec into a comma-list spec
ParamSpec choice(std::string name, std::string default_value, std::vector<std::string> choices,
                 std::string help);

/// Parameter values after parsing and validation; remembers which were given explicitly.
class ParamValues {
 public:
  /// Parses text values (by parameter name) against the specs; missing ones take defaults.
  /// Unknown names, malformed numbers and out-of-range values throw ParameterError.
  static ParamValues parse(const std::vector<ParamSpec>& specs,
                           const std::map<std::string, std::string>& given_text);

  [[nodiscard]] double number(const std::string& name) const;
  [[nodiscard]] long integer(const std::string& name) const;
  [[nodiscard]] const std::vector<double>& list(const std::string& name) const;
  [[nodiscard]] const std::string& choice(const std::string& name) const;
  [[nodiscard]] bool was_given(const std::string& name) const { return given_.count(name) > 0; }
  /// True when the parameter has a value (given, or by default).
  [[nodiscard]] bool has(const std::string& name) const { return text_.count(name) > 0; }
  /// All values in text form (for JSON/HDF5 provenance).
  [[nodiscard]] std::map<std::string, std::string> as_text() const;
  /// Programmatic override (validated like user input).
  void set(const std::vector<ParamSpec>& specs, const std::string& name, const std::string& text);
  /// The given parameters whose value was never read (by this object or a copy of it): after a
  /// scene is built, those that do not apply to the run asked for (--ny in 1D, say).
  [[nodiscard]] std::vector<std::string> given_but_unread() const;

 private:
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::string> choices_;
  std::map<std::string, std::string> text_;
  std::set<std::string> given_;
  /// Names whose value was read; shared by copies (a scene may keep one).
  std::shared_ptr<std::set<std::string>> read_ = std::make_shared<std::set<std::string>>();
};

/// Parses "a,b,c" or "start:stop:count" (count points, both ends included) into numbers.
/// `what` names the parameter in error messages. A list longer than `max_values` is refused
/// before any value is stored, so a count of 1e8 costs nothing.
std::vector<double> parse_number_list(const std::string& text, const std::string& what,
                                      std::size_t max_values);
/// Parses one finite double; throws ParameterError naming `what` on failure.
double parse_number(const std::string& text, const std::string& what);

/// Per-species lists: all given lists must have the same length n, or length 1 (then broadcast
/// to n). Returns n; throws ParameterError naming the mismatched parameters otherwise.
std::size_t species_count(const ParamValues& values, const std::vector<std::string>& names);
/// The list `name` broadcast to n entries (see species_count).
std::vector<double> species_list(const ParamValues& values, const std::string& name, std::size_t n);

/// The entry of `entries` (anything with a `name` member) called `name`; otherwise a
/// ParameterError "unknown <kind> '<name>' (known: a, b, ...)".
template <class Entries>
const auto& find_by_name(const Entries& entries, const std::string& name, const std::string& kind) {
  for (const auto& e : entries)
    if (e.name == name) return e;
  std::string known;
  for (const auto& e : entries) known += (known.empty() ? "" : ", ") + e.name;
  throw ParameterError("unknown " + kind + " '" + name + "' (known: " + known + ")");
}

}  // namespace multigrain
