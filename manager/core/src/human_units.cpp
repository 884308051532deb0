#include "mhm/core/human_units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mhm::core {

namespace {

std::string printed(const char* format, auto... values) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, format, values...);
  return n < 0 ? std::string("-") : std::string(buf, static_cast<std::size_t>(std::min<int>(n, sizeof buf - 1)));
}

// Trailing zeros of a fraction say nothing: "2.50" -> "2.5", "2.0" -> "2".
std::string trimmed(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

std::string figure(double v, int significant) {
  if (!std::isfinite(v)) return "-";
  if (v == 0.0) return "0";
  significant = std::max(1, significant);
  const int magnitude = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  int decimals = std::max(0, significant - 1 - magnitude);
  // Rounding may carry into one more integer digit (9.996 -> "10.0"): one
  // decimal fewer then keeps the digits asked for.
  const double scale = std::pow(10.0, decimals);
  if (decimals > 0 && std::fabs(std::round(v * scale) / scale) >= std::pow(10.0, magnitude + 1)) --decimals;
  std::string s = trimmed(printed("%.*f", decimals, v));
  return s == "-0" ? "0" : s;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "-";
  if (seconds < 1e-3) return figure(seconds * 1e6) + " us";
  if (seconds < 1.0) return figure(seconds * 1e3) + " ms";
  if (seconds < 60.0) return figure(seconds) + " s";
  const auto whole = static_cast<long long>(std::llround(seconds));
  if (whole < 3600) return printed("%lld min %02lld s", whole / 60, whole % 60);
  const long long minutes = (whole + 30) / 60;
  return printed("%lld h %02lld min", minutes / 60, minutes % 60);
}

std::string duration_text_us(TimeUs us) { return duration_text(static_cast<double>(us) / 1e6); }

std::string since_start(TimeUs elapsed_us) {
  const char* sign = elapsed_us < 0 ? "-" : "+";
  const long long tenths = std::llabs(elapsed_us) / 100000;
  const long long s = tenths / 10;
  return printed("%s%02lld:%02lld:%02lld.%lld", sign, s / 3600, (s / 60) % 60, s % 60, tenths % 10);
}

std::string percent(double part, double whole) {
  if (!(whole > 0.0) || !std::isfinite(part)) return "-";
  return figure(100.0 * part / whole, 3) + " %";
}

}  // namespace mhm::core
