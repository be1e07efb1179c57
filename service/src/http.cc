#include "http.h"

#include <cctype>

namespace cyclo::service {

json body_of(const httplib::Request& req) { return api::parse_json(req.body); }

std::string id_param(const std::smatch& m, const char* what) {
  const std::string id = m[1].str();
  if (!is_ulid(id)) {
    throw HttpError(400, "invalid_id", "'" + api::message_text(id, 64) + "' is not a " + what +
                                           " id (26 characters of Crockford base32, a ULID)");
  }
  return id;
}

void only_params(const httplib::Request& req, std::initializer_list<const char*> known) {
  for (const auto& [k, v] : req.params) {
    bool ok = false;
    for (const char* n : known) ok = ok || k == n;
    if (!ok) throw HttpError(400, "invalid_parameter", "unknown query parameter '" + api::message_text(k, 64) + "'");
  }
}

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(api::json_text(body), "application/json");
}

bool is_json_media_type(const std::string& value) {
  std::string v;
  for (char c : value) v += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto semi = v.find(';');
  const auto trim = [](std::string t) {
    const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  if (trim(v.substr(0, semi)) != "application/json") return false;
  for (auto at = semi; at != std::string::npos;) {
    const auto next = v.find(';', at + 1);
    const std::string param = trim(v.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1));
    at = next;
    if (param.rfind("charset=", 0) != 0) continue;
    std::string cs = param.substr(8);
    if (cs.size() >= 2 && cs.front() == '"' && cs.back() == '"') cs = cs.substr(1, cs.size() - 2);
    if (cs != "utf-8" && cs != "utf8") return false;
  }
  return true;
}

bool has_body(const httplib::Request& req) {
  if (req.has_header("Transfer-Encoding")) return true;
  const std::string n = req.get_header_value("Content-Length");
  return !n.empty() && n.find_first_not_of('0') != std::string::npos;
}

bool prefers_async(const httplib::Request& req) {
  for (std::size_t i = 0, n = req.get_header_value_count("Prefer"); i < n; ++i) {
    std::string v = req.get_header_value("Prefer", i);
    for (auto& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::size_t at = 0;
    while ((at = v.find("respond-async", at)) != std::string::npos) {
      const bool start = at == 0 || v[at - 1] == ' ' || v[at - 1] == ',' || v[at - 1] == '\t';
      const std::size_t end = at + 13;
      if (start && (end == v.size() || v[end] == ',' || v[end] == ';' || v[end] == ' ')) return true;
      at = end;
    }
  }
  return false;
}

}  // namespace cyclo::service
