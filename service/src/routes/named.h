// Resources stored once under a name and never changed (aerofoils, calibrations): the routes they share.
//
//   POST <collection>         decode the body in a compute slot, store it; a taken name is 409 name_taken at /name
//   GET  <collection>         one page, newest first (send_page)
//   GET  <collection>/{name}  a name that is no valid name is 400 invalid_id; none stored is 404
//
// Each resource gives its document, how a body becomes a record, and the store's calls; routes of its own
// (an aerofoil's polar.svg) find a record with find().
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "../service_impl.h"

namespace cyclo::service {

template <class Record>
struct NamedResource {
  std::string collection;                      ///< "/v1/aerofoils"
  std::string noun;                            ///< "aerofoil"
  bool (*valid_name)(const std::string&);      ///< 1-64 of A-Z a-z 0-9 . _ -
  std::string new_name_hint;                   ///< how to choose another name ("give the new one its own name")
  std::function<json(const Record&)> doc;
  std::function<Record(const json& body)> decode;  ///< runs in a compute slot
  std::function<void(const Record&)> put;          ///< throws StoreConflict for a taken name
  std::function<std::optional<Record>(const std::string& name, bool with_request)> get;
  std::function<std::vector<Record>(int limit, const std::optional<std::string>& before)> list;

  /// The stored record the path's name names (400 invalid_id, 404 not_found).
  Record find(const std::smatch& m, bool with_request = false) const {
    const std::string name = m[1].str();
    if (!valid_name(name))
      throw HttpError(400, "invalid_id",
                      "'" + api::message_text(name, 64) + "' is not " + article() + noun + " name (1-64 of A-Z a-z 0-9 . _ -)");
    auto r = get(name, with_request);
    if (!r) throw HttpError(404, "not_found", "no " + noun + " " + name);
    return *r;
  }

  /// POST, GET of the collection and GET of one; `show` (optional) adds to the one's document. `s` is the
  /// service (Service::Impl: its add and compute_slot).
  template <class Server>
  void add_routes(Server& s, std::function<void(const Record&, json&)> show = {}) const {
    const NamedResource spec = *this;
    s.add("POST", collection, Access::kWrite, [&s, spec](const auto& req, auto& res, const auto&) {
      const json body = body_of(req);
      const Record rec = [&] {
        auto ticket = s.compute_slot();
        return spec.decode(body);
      }();
      try {
        spec.put(rec);
      } catch (const StoreConflict&) {
        throw HttpError(409, "name_taken",
                        spec.article() + spec.noun + " named '" + rec.name + "' is stored already; stored " + spec.noun +
                            "s never change, so " + spec.new_name_hint,
                        "/name");
      }
      res.set_header("Location", spec.collection + "/" + rec.name);
      send_json(res, 201, spec.doc(rec));
    });
    s.add("GET", collection, Access::kRead, [spec](const auto& req, auto& res, const auto&) {
      send_page(req, res, spec.collection, spec.noun, spec.list, spec.doc);
    });
    s.add("GET", collection + "/{name}", Access::kRead, [spec, show](const auto&, auto& res, const auto& m) {
      const Record r = spec.find(m);
      json doc = spec.doc(r);
      if (show) show(r, doc);
      send_json(res, 200, doc);
    });
  }

 private:
  std::string article() const { return std::string("aeiou").find(noun.front()) == std::string::npos ? "a " : "an "; }
};

}  // namespace cyclo::service
