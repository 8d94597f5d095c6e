// Parameter parsing and validation (see params.hpp).
#include "multigrain/common/params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace multigrain {
namespace {

std::string format_bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

const ParamSpec& find_spec(const std::vector<ParamSpec>& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : specs) known += (known.empty() ? "--" : ", --") + s.name;
  throw ParameterError(fmt::format("unknown parameter --{} (known: {})", name, known));
}

bool in_range(const ParamSpec& s, double v) {
  if (s.lo_open ? !(v > s.lo) : !(v >= s.lo)) return false;
  if (s.hi_open ? !(v < s.hi) : !(v <= s.hi)) return false;
  return true;
}

std::vector<double> parse_values(const ParamSpec& s, const std::string& text) {
  const std::string what = "--" + s.name;
  std::vector<double> v;
  if (s.kind == ParamKind::kNumber) {
    v.push_back(parse_number(text, what));
  } else {
    v = parse_number_list(text, what, s.max_values);
  }
  for (double x : v) {
    if (!in_range(s, x))
      throw ParameterError(fmt::format("parameter {}: value {} is outside the allowed range {}",
                                       what, x, s.range_text()));
    if (s.integer && x != std::floor(x))
      throw ParameterError(
          fmt::format("parameter {}: value {} must be an integer in {}", what, x, s.range_text()));
  }
  return v;
}

}  // namespace

std::string ParamSpec::range_text() const {
  if (kind == ParamKind::kChoice) {
    std::string r = "{";
    for (std::size_t i = 0; i < choices.size(); ++i) r += (i ? ", " : "") + choices[i];
    return r + "}";
  }
  std::string r = fmt::format("{}{}, {}{}", lo_open ? "(" : "[", format_bound(lo), format_bound(hi),
                              hi_open ? ")" : "]");
  if (integer) r += " integer";
  return r;
}

std::string ParamSpec::describe() const {
  std::string d = help;
  d += fmt::format(" [unit: {}; default: {}; allowed: {}{}]", unit.empty() ? "1" : unit,
                   default_value.empty() ? "none" : default_value, range_text(),
                   kind == ParamKind::kList ? "; comma list or start:stop:count" : "");
  return d;
}

ParamSpec number(std::string name, std::string default_value, std::string unit, std::string help,
                 double lo, double hi, bool lo_open, bool hi_open) {
  ParamSpec s;
  s.name = std::move(name);
  s.default_value = std::move(default_value);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.lo = lo;
  s.hi = hi;
  s.lo_open = lo_open;
  s.hi_open = hi_open;
  return s;
}

ParamSpec positive(std::string name, std::string default_value, std::string unit,
                   std::string help) {
  return number(std::move(name), std::move(default_value), std::move(unit), std::move(help), 0.0,
                std::numeric_limits<double>::infinity(), true, true);
}

ParamSpec non_negative(std::string name, std::string default_value, std::string unit,
                       std::string help) {
  return number(std::move(name), std::move(default_value), std::move(unit), std::move(help), 0.0,
                std::numeric_limits<double>::infinity(), false, true);
}

ParamSpec integer(std::string name, std::string default_value, std::string help, long lo, long hi) {
  ParamSpec s = number(std::move(name), std::move(default_value), "", std::move(help),
                       static_cast<double>(lo), static_cast<double>(hi));
  s.integer = true;
  return s;
}

ParamSpec list(ParamSpec spec) {
  spec.kind = ParamKind::kList;
  return spec;
}

ParamSpec choice(std::string name, std::string default_value, std::vector<std::string> choices,
                 std::string help) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::kChoice;
  s.default_value = std::move(default_value);
  s.help = std::move(help);
  s.choices = std::move(choices);
  return s;
}

double parse_number(const std::string& text, const std::string& what) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && *first == ' ') ++first;
  if (first < last && *first == '+') ++first;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || first == last)
    throw ParameterError(fmt::format("parameter {}: '{}' is not a number", what, text));
  if (!std::isfinite(value))
    throw ParameterError(fmt::format("parameter {}: '{}' is not a finite number", what, text));
  return value;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what,
                                      std::size_t max_values) {
  std::vector<double> out;
  const auto refuse_count = [&](double count) {
    throw ParameterError(fmt::format("parameter {}: '{}' holds {} values; at most {} are allowed",
                                     what, text, count, max_values));
  };
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t pos; (pos = text.find(':', start)) != std::string::npos; start = pos + 1)
      parts.push_back(text.substr(start, pos - start));
    parts.push_back(text.substr(start));
    if (parts.size() != 3)
      throw ParameterError(fmt::format("parameter {}: '{}' must be start:stop:count", what, text));
    const double a = parse_number(parts[0], what);
    const double b = parse_number(parts[1], what);
    const double c = parse_number(parts[2], what);
    if (c < 1 || c != std::floor(c))
      throw ParameterError(fmt::format("parameter {}: count in '{}' must be an integer in [1, {}]",
                                       what, text, max_values));
    if (c > static_cast<double>(max_values)) refuse_count(c);
    const auto n = static_cast<std::size_t>(c);
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      out[i] = n == 1 ? a : a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
    return out;
  }
  const auto commas = static_cast<std::size_t>(std::count(text.begin(), text.end(), ','));
  if (commas >= max_values) refuse_count(static_cast<double>(commas + 1));
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = text.find(',', start);
    out.push_back(parse_number(text.substr(start, pos - start), what));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return out;
}

ParamValues ParamValues::parse(const std::vector<ParamSpec>& specs,
                               const std::map<std::string, std::string>& given_text) {
  ParamValues values;
  for (const auto& [name, text] : given_text) find_spec(specs, name);  // reject unknown names
  for (const auto& s : specs) {
    const auto it = given_text.find(s.name);
    if (it == given_text.end()) {
      if (s.default_value.empty()) continue;  // optional parameter without default
      values.set(specs, s.name, s.default_value);
    } else {
      values.set(specs, s.name, it->second);
      values.given_.insert(s.name);
    }
  }
  return values;
}

void ParamValues::set(const std::vector<ParamSpec>& specs, const std::string& name,
                      const std::string& text) {
  const ParamSpec& s = find_spec(specs, name);
  if (s.kind == ParamKind::kChoice) {
    if (std::find(s.choices.begin(), s.choices.end(), text) == s.choices.end())
      throw ParameterError(
          fmt::format("parameter --{}: '{}' is not one of {}", name, text, s.range_text()));
    choices_[name] = text;
  } else {
    numbers_[name] = parse_values(s, text);
  }
  text_[name] = text;
}

double ParamValues::number(const std::string& name) const {
  const auto& v = list(name);
  if (v.size() != 1) throw ParameterError(fmt::format("parameter --{} takes a single value", name));
  return v.front();
}

long ParamValues::integer(const std::string& name) const {
  return static_cast<long>(number(name));
}

const std::vector<double>& ParamValues::list(const std::string& name) const {
  const auto it = numbers_.find(name);
  if (it == numbers_.end()) throw ParameterError(fmt::format("parameter --{} has no value", name));
  read_->insert(name);
  return it->second;
}

const std::string& ParamValues::choice(const std::string& name) const {
  const auto it = choices_.find(name);
  if (it == choices_.end()) throw ParameterError(fmt::format("parameter --{} has no value", name));
  read_->insert(name);
  return it->second;
}

std::vector<std::string> ParamValues::given_but_unread() const {
  std::vector<std::string> unread;
  for (const auto& name : given_)
    if (!read_->count(name)) unread.push_back(name);
  return unread;
}

std::map<std::string, std::string> ParamValues::as_text() const {
  return text_;
}

std::size_t species_count(const ParamValues& values, const std::vector<std::string>& names) {
  std::size_t n = 1;
  std::string longest;
  for (const auto& name : names) {
    if (!values.has(name)) continue;
    const std::size_t len = values.list(name).size();
    if (len == 1) continue;
    if (n != 1 && len != n)
      throw ParameterError(fmt::format(
          "per-species parameters --{} ({} values) and --{} ({} values) must have the same "
          "length (or one value, used for every species)",
          longest, n, name, len));
    n = len;
    longest = name;
  }
  return n;
}

std::vector<double> species_list(const ParamValues& values, const std::string& name,
                                 std::size_t n) {
  const auto& v = values.list(name);
  if (v.size() == n) return v;
  if (v.size() == 1) return std::vector<double>(n, v.front());
  throw ParameterError(fmt::format(
      "parameter --{} has {} values, expected {} (one per species) or 1", name, v.size(), n));
}

}  // namespace multigrain
