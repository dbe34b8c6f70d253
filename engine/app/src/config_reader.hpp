// Typed reading of RunSettings with the table's defaults (run_config.cpp resolves a run from it).
#pragma once
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gustmc/error.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

/// The table entry of `name`, or nullptr.
const ConfigKey* find_config_key(std::string_view name);
/// The default of a key that has one.
const ConfigValue& default_config_value(const ConfigKey& key);

/// s += separator + item (separator only between items).
inline void append_item(std::string& s, std::string_view item, std::string_view separator) {
  if (!s.empty()) s += separator;
  s += item;
}

/// Typed access with defaults.
class Reader {
 public:
  explicit Reader(const RunSettings& s) : s_(s) {}
  bool given(std::string_view key) const { return s_.has(key); }
  const ConfigValue& raw(std::string_view key) const {
    auto it = s_.values().find(key);
    if (it != s_.values().end()) return it->second;
    return default_config_value(*find_config_key(key));
  }
  double number(std::string_view key) const { return std::get<double>(raw(key)); }
  std::int64_t integer(std::string_view key) const { return std::get<std::int64_t>(raw(key)); }
  bool boolean(std::string_view key) const { return std::get<bool>(raw(key)); }
  const std::string& string(std::string_view key) const { return std::get<std::string>(raw(key)); }
  const std::vector<std::string>& list(std::string_view key) const {
    static const std::vector<std::string> none;
    return given(key) || !find_config_key(key)->default_toml.empty()
               ? std::get<std::vector<std::string>>(raw(key))
               : none;
  }
  const std::vector<double>& numbers(std::string_view key) const {
    static const std::vector<double> none;
    return given(key) || !find_config_key(key)->default_toml.empty()
               ? std::get<std::vector<double>>(raw(key))
               : none;
  }
  /// One of several spellings of the same quantity (ft, m, or a time times V); at most one given.
  double pick(std::initializer_list<std::pair<const char*, double>> spellings) const {
    const char* chosen = nullptr;
    double factor = 1;
    for (const auto& [key, f] : spellings)
      if (given(key)) {
        if (chosen)
          throw Error(Errc::invalid_input, key,
                      std::string("sets the same quantity as ") + chosen +
                          ": give one of them, not both");
        chosen = key;
        factor = f;
      }
    if (!chosen) return number(spellings.begin()->first);
    return number(chosen) * factor;
  }

 private:
  const RunSettings& s_;
};

}  // namespace gustmc
