// SPDX-License-Identifier: MIT
#pragma once
// Which Arduino pin does what, read from the firmware's own pin header (one source of truth):
// every `constexpr <int type> kName = N;` or `#define NAME N` is a named value. A role (e.g.
// "sonar_middle_echo") is resolved from those names by word match with synonyms, unless given
// explicitly with --pin role=VALUE (a number, D22/A3, or a constant name from the header).
#include <map>
#include <string>
#include <vector>

namespace harness {

class PinMap {
 public:
  /// Read the named integer constants of a C/C++ header; false when the file cannot be read.
  bool load_header(const std::string& path);
  /// role=VALUE override.
  bool set(const std::string& assignment, std::string* error);
  /// Resolve a role: explicit override, else the header constant whose words match the role's
  /// (each role word or one of its synonyms present, no unrelated words); fallback when none.
  int get(const std::string& role, int fallback) const;
  /// The header constant a role resolved to ("" for an override or the fallback).
  std::string source(const std::string& role) const;
  /// Constant by exact name; fallback when absent.
  int value(const std::string& name, int fallback) const;
  const std::map<std::string, long>& constants() const { return _constants; }
  std::vector<std::string> roles_used() const;

 private:
  bool match(const std::string& role, std::string* name, long* value) const;
  std::map<std::string, long> _constants;
  std::map<std::string, std::string> _overrides;
  mutable std::map<std::string, std::pair<std::string, int>> _resolved;
};

}  // namespace harness
