#include "cyclo/api/reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cyclo::api {
namespace {

std::string describe(const json& v) {
  std::string s = v.dump();
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

std::string type_name(const json& v) {
  if (v.is_boolean()) return "boolean";
  if (v.is_number_integer() || v.is_number_unsigned()) return "integer";
  if (v.is_number()) return "number";
  return v.type_name();
}

std::string range_text(const Range& r) {
  std::ostringstream o;
  o.precision(10);
  if (r.min && r.max) {
    o << (r.min_exclusive ? "(" : "[") << *r.min << ", " << *r.max << (r.max_exclusive ? ")" : "]");
  } else if (r.min) {
    o << (r.min_exclusive ? "> " : ">= ") << *r.min;
  } else if (r.max) {
    o << (r.max_exclusive ? "< " : "<= ") << *r.max;
  }
  return o.str();
}

std::string where(const std::string& pointer) { return pointer.empty() ? "the document" : pointer; }

}  // namespace

FieldError::FieldError(std::string c, std::string p, std::string e, std::string g, std::string detail)
    : std::runtime_error(detail.empty() ? where(p) + ": expected " + e + ", got " + g : where(p) + ": " + detail),
      code(std::move(c)),
      pointer(std::move(p)),
      expected(std::move(e)),
      got(std::move(g)),
      detail(std::move(detail)) {}

std::string format_number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

json parse_json(std::string_view text) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    const auto colon = msg.find("parse error");
    if (colon != std::string::npos) msg = msg.substr(colon);
    throw FieldError(code::kInvalidJson, "", "a JSON document",
                     "malformed JSON close to byte " + std::to_string(e.byte), msg);
  }
}

json error_to_json(const FieldError& e) {
  return json{{"code", e.code}, {"pointer", e.pointer}, {"message", e.what()}, {"expected", e.expected},
              {"got", e.got}};
}

std::string pointer_child(const std::string& pointer, std::string_view member) {
  std::string out = pointer + "/";
  for (char ch : member) {
    if (ch == '~') out += "~0";
    else if (ch == '/') out += "~1";
    else out += ch;
  }
  return out;
}

std::string pointer_index(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

const json Reader::kEmptyObject = json::object();
const json Reader::kEmptyArray = json::array();

Reader::Reader(const json& j, std::string pointer) : j_(j), pointer_(std::move(pointer)) {
  if (!j_.is_object()) throw FieldError(code::kWrongType, pointer_, "an object", type_name(j_) + " " + describe(j_));
}

bool Reader::has(std::string_view member) const { return j_.contains(member); }

const json* Reader::find(std::string_view member) {
  auto it = j_.find(member);
  if (it == j_.end()) return nullptr;
  read_.emplace_back(member);
  return &*it;
}

const json* Reader::raw(std::string_view member) { return find(member); }

double Reader::check_number(const json& v, const std::string& p, Range r) {
  if (!v.is_number()) throw FieldError(code::kWrongType, p, "a number", type_name(v) + " " + describe(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw FieldError(code::kOutOfRange, p, "a finite number", describe(v));
  const bool below = r.min && (r.min_exclusive ? !(x > *r.min) : !(x >= *r.min));
  const bool above = r.max && (r.max_exclusive ? !(x < *r.max) : !(x <= *r.max));
  if (below || above) throw FieldError(code::kOutOfRange, p, "a number " + range_text(r), describe(v));
  return x;
}

int Reader::check_integer(const json& v, const std::string& p, Range r) {
  const bool integral = v.is_number_integer() || v.is_number_unsigned() ||
                        (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
  if (!integral) throw FieldError(code::kWrongType, p, "an integer", type_name(v) + " " + describe(v));
  const double x = check_number(v, p, r);
  if (std::abs(x) > 2e9) throw FieldError(code::kOutOfRange, p, "an integer " + range_text(r), describe(v));
  return static_cast<int>(x);
}

double Reader::number(std::string_view m, double fallback, Range r) {
  const auto v = optional_number(m, r);
  return v ? *v : fallback;
}

std::optional<double> Reader::optional_number(std::string_view m, Range r) {
  const json* v = find(m);
  if (!v) return std::nullopt;
  return check_number(*v, pointer_of(m), r);
}

double Reader::required_number(std::string_view m, Range r) {
  const json* v = find(m);
  if (!v) throw FieldError(code::kMissingField, pointer_of(m), "a number " + range_text(r), "absent");
  return check_number(*v, pointer_of(m), r);
}

int Reader::integer(std::string_view m, int fallback, Range r) {
  const auto v = optional_integer(m, r);
  return v ? *v : fallback;
}

std::optional<int> Reader::optional_integer(std::string_view m, Range r) {
  const json* v = find(m);
  if (!v) return std::nullopt;
  return check_integer(*v, pointer_of(m), r);
}

bool Reader::boolean(std::string_view m, bool fallback) {
  const json* v = find(m);
  if (!v) return fallback;
  if (!v->is_boolean()) throw FieldError(code::kWrongType, pointer_of(m), "a boolean", type_name(*v) + " " + describe(*v));
  return v->get<bool>();
}

std::string Reader::string(std::string_view m, std::string fallback, const std::vector<std::string>& allowed) {
  const json* v = find(m);
  if (!v) return fallback;
  if (!v->is_string()) throw FieldError(code::kWrongType, pointer_of(m), "a string", type_name(*v) + " " + describe(*v));
  std::string s = v->get<std::string>();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    throw FieldError(code::kInvalidValue, pointer_of(m), "one of " + list, describe(*v));
  }
  return s;
}

std::optional<Reader> Reader::optional_object(std::string_view m) {
  const json* v = find(m);
  if (!v) return std::nullopt;
  return Reader(*v, pointer_of(m));
}

Reader Reader::object(std::string_view m) {
  const json* v = find(m);
  return Reader(v ? *v : kEmptyObject, pointer_of(m));
}

const json& Reader::array(std::string_view m, std::size_t max_items) {
  const json* v = find(m);
  if (!v) return kEmptyArray;
  if (!v->is_array()) throw FieldError(code::kWrongType, pointer_of(m), "an array", type_name(*v) + " " + describe(*v));
  if (v->size() > max_items)
    throw FieldError(code::kOutOfRange, pointer_of(m), "at most " + std::to_string(max_items) + " items",
                     std::to_string(v->size()) + " items");
  return *v;
}

void Reader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (std::find(read_.begin(), read_.end(), it.key()) == read_.end()) {
      throw FieldError(code::kUnknownField, pointer_child(pointer_, it.key()), "no such field here",
                       "\"" + it.key() + "\"", "unknown field \"" + it.key() + "\"");
    }
  }
}

}  // namespace cyclo::api
