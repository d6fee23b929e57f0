// SPDX-License-Identifier: MIT
#include "pins.h"

#include <cctype>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "avr_sim.h"

namespace harness {
namespace {

// Words of a constant name: kPinSonarLeftTrig / PIN_SONAR_LEFT_TRIG / kSonarLeftTrigPin.
std::vector<std::string> words(const std::string& name) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '_') {
      flush();
      continue;
    }
    const bool upper = isupper(static_cast<unsigned char>(c));
    const bool prev_lower = i > 0 && (islower(static_cast<unsigned char>(name[i - 1])) ||
                                      isdigit(static_cast<unsigned char>(name[i - 1])));
    if (upper && prev_lower) flush();
    cur.push_back(static_cast<char>(tolower(static_cast<unsigned char>(c))));
  }
  flush();
  // A leading 'k' of kName is the constant prefix, not a word.
  if (!out.empty() && out[0] == "k") out.erase(out.begin());
  return out;
}

// Synonym groups: a role word matches any word of its group.
const std::vector<std::set<std::string>>& groups() {
  static const std::vector<std::set<std::string>> g = {
      {"trig", "trigger", "trg"},
      {"echo", "ech"},
      {"enc", "encoder", "wheel"},
      {"mid", "middle", "center", "centre", "front", "m"},
      {"left", "l"},
      {"right", "r"},
      {"ir", "line"},
      {"latch", "lat", "rclk", "stcp"},
      {"clk", "clock", "shcp", "srclk"},
      {"data", "ser", "ds", "dat", "sda"},
      {"uart", "serial", "usart", "port", "hwserial"},
      {"enable", "en", "oe"},
      {"cs", "ss", "chipselect", "select"},
      {"sd"},
      {"sonar", "us", "ultrasonic", "hcsr04"},
      {"shield", "motor", "hc595", "595", "dir"},
      {"pwm", "speed"},
      {"1", "m1", "motor1"},
      {"2", "m2", "motor2"},
      {"3", "m3", "motor3"},
      {"4", "m4", "motor4"},
  };
  return g;
}

// Words that carry no meaning for matching.
// Roles whose constant is an array element (firmware/hal_avr/board_pins.h) or has a name the
// word match cannot guess.
const std::map<std::string, std::vector<std::string>>& aliases() {
  static const std::map<std::string, std::vector<std::string>> a = {
      {"sonar_left_trig", {"kSonarTrig[0]"}},   {"sonar_middle_trig", {"kSonarTrig[1]"}},
      {"sonar_right_trig", {"kSonarTrig[2]"}},  {"sonar_left_echo", {"kSonarEcho[0]"}},
      {"sonar_middle_echo", {"kSonarEcho[1]"}}, {"sonar_right_echo", {"kSonarEcho[2]"}},
      {"pwm_m1", {"kShieldPwm[0]"}},            {"pwm_m2", {"kShieldPwm[1]"}},
      {"pwm_m3", {"kShieldPwm[2]"}},            {"pwm_m4", {"kShieldPwm[3]"}},
      {"shield_left_mask", {"kShieldLeftMask"}}, {"shield_invert_mask", {"kShieldInvertMask"}},
  };
  return a;
}

bool filler(const std::string& w) { return w == "pin" || w == "pins" || w == "k" || w == "io" || w == "arduino"; }

bool same_group(const std::string& a, const std::string& b) {
  if (a == b) return true;
  for (const auto& g : groups()) {
    if (g.count(a) && g.count(b)) return true;
  }
  return false;
}

}  // namespace

bool PinMap::load_header(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  static const std::regex kConst(
      R"((?:constexpr|const)\s+(?:static\s+)?(?:unsigned\s+)?[A-Za-z_0-9:]+\s+([A-Za-z_][A-Za-z_0-9]*)\s*(?:=|\{)\s*(0x[0-9A-Fa-f]+|\d+|'.')\s*\}?\s*;)");
  static const std::regex kDefine(R"(#\s*define\s+([A-Za-z_][A-Za-z_0-9]*)\s+\(?\s*(0x[0-9A-Fa-f]+|\d+|'.')\s*\)?\s*(?:\n|//|/\*))");
  // constexpr uint8_t kSonarTrig[3] = {22, 24, 26};  ->  kSonarTrig[0] = 22, ...
  static const std::regex kArray(
      R"((?:constexpr|const)\s+(?:static\s+)?(?:unsigned\s+)?[A-Za-z_0-9:]+\s+([A-Za-z_][A-Za-z_0-9]*)\s*\[\s*\d*\s*\]\s*=?\s*\{([^}]*)\}\s*;)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kArray); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    std::stringstream items((*it)[2].str());
    std::string item;
    int i = 0;
    while (std::getline(items, item, ',')) {
      try {
        _constants[name + "[" + std::to_string(i) + "]"] = std::stol(item, nullptr, 0);
      } catch (...) {
      }
      ++i;
    }
  }
  for (const std::regex* re : {&kConst, &kDefine}) {
    for (auto it = std::sregex_iterator(text.begin(), text.end(), *re); it != std::sregex_iterator(); ++it) {
      const std::string name = (*it)[1];
      const std::string v = (*it)[2];
      long value = 0;
      if (v.size() == 3 && v[0] == '\'') {
        value = v[1];
      } else {
        value = std::stol(v, nullptr, 0);
      }
      _constants[name] = value;
    }
  }
  return true;
}

bool PinMap::set(const std::string& a, std::string* error) {
  const size_t eq = a.find('=');
  if (eq == std::string::npos || eq == 0) {
    if (error) *error = "expected ROLE=VALUE, got '" + a + "'";
    return false;
  }
  _overrides[a.substr(0, eq)] = a.substr(eq + 1);
  return true;
}

int PinMap::value(const std::string& name, int fallback) const {
  auto it = _constants.find(name);
  return it == _constants.end() ? fallback : static_cast<int>(it->second);
}

bool PinMap::match(const std::string& role, std::string* name, long* value) const {
  std::vector<std::string> rw;
  {
    std::string cur;
    for (char c : role) {
      if (c == '_') {
        if (!cur.empty()) rw.push_back(cur);
        cur.clear();
      } else {
        cur.push_back(c);
      }
    }
    if (!cur.empty()) rw.push_back(cur);
  }
  auto al = aliases().find(role);
  if (al != aliases().end()) {
    for (const auto& n : al->second) {
      auto c = _constants.find(n);
      if (c != _constants.end()) {
        *name = c->first;
        *value = c->second;
        return true;
      }
    }
  }
  int best_score = -1;
  for (const auto& kv : _constants) {
    if (kv.first.find('[') != std::string::npos) continue;
    std::vector<std::string> nw;
    for (const auto& w : words(kv.first)) {
      if (!filler(w)) nw.push_back(w);
    }
    // Every role word must be present, and every name word must be a role word.
    bool ok = true;
    for (const auto& r : rw) {
      bool found = false;
      for (const auto& n : nw) found = found || same_group(r, n);
      ok = ok && found;
    }
    for (const auto& n : nw) {
      bool found = false;
      for (const auto& r : rw) found = found || same_group(r, n);
      ok = ok && found;
    }
    if (!ok) continue;
    const int score = static_cast<int>(100 - nw.size());
    if (score > best_score) {
      best_score = score;
      *name = kv.first;
      *value = kv.second;
    }
  }
  return best_score >= 0;
}

int PinMap::get(const std::string& role, int fallback) const {
  auto cached = _resolved.find(role);
  if (cached != _resolved.end()) return cached->second.second;
  int result = fallback;
  std::string src;
  auto o = _overrides.find(role);
  if (o != _overrides.end()) {
    const int p = parse_pin(o->second);
    if (p >= 0) {
      result = p;
    } else if (_constants.count(o->second)) {
      result = static_cast<int>(_constants.at(o->second));
      src = o->second;
    } else {
      try {
        result = std::stoi(o->second, nullptr, 0);
      } catch (...) {
        result = fallback;
      }
    }
  } else {
    std::string name;
    long v = 0;
    if (match(role, &name, &v)) {
      result = static_cast<int>(v);
      src = name;
    } else {
      src = "(default)";
    }
  }
  _resolved[role] = {src, result};
  return result;
}

std::string PinMap::source(const std::string& role) const {
  auto it = _resolved.find(role);
  return it == _resolved.end() ? std::string() : it->second.first;
}

std::vector<std::string> PinMap::roles_used() const {
  std::vector<std::string> out;
  for (const auto& kv : _resolved) out.push_back(kv.first);
  return out;
}

}  // namespace harness
