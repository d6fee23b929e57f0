// SPDX-License-Identifier: MIT
#pragma once
// A minimal JSON value for the harness report (objects keep insertion order).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace harness {

class Json {
 public:
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : _kind(Kind::kBool), _b(b) {}
  Json(int v) : _kind(Kind::kNumber), _n(v), _int(true) {}
  Json(unsigned v) : _kind(Kind::kNumber), _n(v), _int(true) {}
  Json(long v) : _kind(Kind::kNumber), _n(static_cast<double>(v)), _int(true) {}
  Json(unsigned long v) : _kind(Kind::kNumber), _n(static_cast<double>(v)), _int(true) {}
  Json(long long v) : _kind(Kind::kNumber), _n(static_cast<double>(v)), _int(true) {}
  Json(unsigned long long v) : _kind(Kind::kNumber), _n(static_cast<double>(v)), _int(true) {}
  Json(double v) : _kind(Kind::kNumber), _n(v) {}
  Json(const char* s) : _kind(Kind::kString), _s(s) {}
  Json(std::string s) : _kind(Kind::kString), _s(std::move(s)) {}

  static Json object() {
    Json j;
    j._kind = Kind::kObject;
    return j;
  }
  static Json array() {
    Json j;
    j._kind = Kind::kArray;
    return j;
  }
  /// Object member (created on first use).
  Json& operator[](const std::string& key) {
    if (_kind != Kind::kObject) _kind = Kind::kObject;
    for (auto& kv : _members) {
      if (kv.first == key) return kv.second;
    }
    _members.emplace_back(key, Json());
    return _members.back().second;
  }
  void push(Json v) {
    _kind = Kind::kArray;
    _items.push_back(std::move(v));
  }
  bool is_number() const { return _kind == Kind::kNumber; }
  double number() const { return _n; }
  size_t size() const { return _kind == Kind::kArray ? _items.size() : _members.size(); }

  std::string dump(int indent = 2) const {
    std::string out;
    write(out, indent, 0);
    return out;
  }

 private:
  static void esc(std::string& out, const std::string& s) {
    out.push_back('"');
    for (unsigned char c : s) {
      if (c == '"' || c == '\\') {
        out.push_back('\\');
        out.push_back(static_cast<char>(c));
      } else if (c == '\n') {
        out += "\\n";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c == '\t') {
        out += "\\t";
      } else if (c < 0x20 || c >= 0x7F) {
        char b[8];
        snprintf(b, sizeof(b), "\\u%04x", c);
        out += b;
      } else {
        out.push_back(static_cast<char>(c));
      }
    }
    out.push_back('"');
  }
  void write(std::string& out, int indent, int depth) const {
    const std::string pad(static_cast<size_t>(indent * (depth + 1)), ' ');
    const std::string pad0(static_cast<size_t>(indent * depth), ' ');
    const char* nl = indent ? "\n" : "";
    switch (_kind) {
      case Kind::kNull: out += "null"; return;
      case Kind::kBool: out += _b ? "true" : "false"; return;
      case Kind::kNumber: {
        if (!std::isfinite(_n)) {
          out += "null";
          return;
        }
        char b[40];
        if (_int || (std::fabs(_n) < 1e15 && _n == std::floor(_n) && _int)) {
          snprintf(b, sizeof(b), "%.0f", _n);
        } else {
          snprintf(b, sizeof(b), "%.6g", _n);
        }
        out += b;
        return;
      }
      case Kind::kString: esc(out, _s); return;
      case Kind::kArray: {
        if (_items.empty()) {
          out += "[]";
          return;
        }
        // Arrays of scalars stay on one line.
        bool flat = true;
        for (const auto& i : _items) flat = flat && i._kind != Kind::kArray && i._kind != Kind::kObject;
        out += "[";
        for (size_t i = 0; i < _items.size(); ++i) {
          if (i) out += flat ? ", " : ",";
          if (!flat) out += nl + pad;
          _items[i].write(out, indent, depth + 1);
        }
        if (!flat) out += nl + pad0;
        out += "]";
        return;
      }
      case Kind::kObject: {
        if (_members.empty()) {
          out += "{}";
          return;
        }
        out += "{";
        for (size_t i = 0; i < _members.size(); ++i) {
          if (i) out += ",";
          out += nl + pad;
          esc(out, _members[i].first);
          out += indent ? ": " : ":";
          _members[i].second.write(out, indent, depth + 1);
        }
        out += nl + pad0 + "}";
        return;
      }
    }
  }

  Kind _kind{Kind::kNull};
  bool _b{false};
  double _n{0.0};
  bool _int{false};
  std::string _s;
  std::vector<std::pair<std::string, Json>> _members;
  std::vector<Json> _items;
};

}  // namespace harness
