#include "cyclo/service/pg.h"

#include <libpq-fe.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace cyclo::service::pg {
namespace {

std::string replace_all(std::string s, const std::string& what, const std::string& with) {
  if (what.empty()) return s;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + with.size())) s.replace(at, what.size(), with);
  return s;
}

/// The password of a connection string as libpq reads it ("" when none or unparsable).
std::string password_of(const std::string& uri) {
  char* err = nullptr;
  PQconninfoOption* opts = PQconninfoParse(uri.c_str(), &err);
  if (err) PQfreemem(err);
  std::string out;
  if (!opts) return out;
  for (PQconninfoOption* o = opts; o->keyword; ++o) {
    if (std::strcmp(o->keyword, "password") == 0 && o->val) out = o->val;
  }
  PQconninfoFree(opts);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

/// The password as written in a URI (between "user:" and the '@' before the host), percent-encoding kept.
std::string written_password(const std::string& uri) {
  if (uri.find("://") == std::string::npos) return {};  // any scheme: a mistyped one keeps its password hidden too
  const std::size_t start = uri.find("://") + 3;
  const std::size_t path = uri.find_first_of("/?", start);
  const std::size_t at = uri.rfind('@', path == std::string::npos ? std::string::npos : path);
  if (at == std::string::npos || at < start) return {};
  const std::size_t colon = uri.find(':', start);
  if (colon == std::string::npos || colon > at) return {};
  return uri.substr(colon + 1, at - colon - 1);
}

/// `message` with both spellings of the URI's password replaced by "***".
std::string scrub_password(std::string message, const std::string& uri) {
  return replace_all(replace_all(std::move(message), written_password(uri), "***"), password_of(uri), "***");
}

void quiet_notices(void*, const char*) {}  // NOTICEs ("... already exists, skipping") are not errors

}  // namespace

// ---- Param ----

Param::Param(double v) : kind_(Kind::kText) {
  if (std::isnan(v)) {
    value_ = "NaN";
  } else if (std::isinf(v)) {
    value_ = v > 0 ? "Infinity" : "-Infinity";
  } else {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    value_.assign(buf, r.ptr);
  }
}

// ---- Result ----

Result::Result(pg_result* r) : r_(r) {}
Result::Result(Result&& o) noexcept : r_(o.r_) { o.r_ = nullptr; }
Result& Result::operator=(Result&& o) noexcept {
  if (this != &o) {
    if (r_) PQclear(r_);
    r_ = o.r_;
    o.r_ = nullptr;
  }
  return *this;
}
Result::~Result() {
  if (r_) PQclear(r_);
}

int Result::rows() const { return r_ ? PQntuples(r_) : 0; }
int Result::columns() const { return r_ ? PQnfields(r_) : 0; }

long long Result::affected() const {
  if (!r_) return 0;
  const char* n = PQcmdTuples(r_);
  return n && *n ? std::atoll(n) : 0;
}

void Result::check(int row, int col) const {
  if (!r_ || row < 0 || row >= PQntuples(r_) || col < 0 || col >= PQnfields(r_)) {
    throw Error("", "pg: no value at row " + std::to_string(row) + ", column " + std::to_string(col) + " (the result has " +
                        std::to_string(rows()) + " rows, " + std::to_string(columns()) + " columns)");
  }
}

bool Result::is_null(int row, int col) const {
  check(row, col);
  return PQgetisnull(r_, row, col) != 0;
}

std::string Result::text(int row, int col) const {
  check(row, col);
  if (PQgetisnull(r_, row, col)) return {};
  return std::string(PQgetvalue(r_, row, col), static_cast<std::size_t>(PQgetlength(r_, row, col)));
}

std::string Result::bytes(int row, int col) const {
  check(row, col);
  if (PQgetisnull(r_, row, col)) return {};
  if (PQfformat(r_, col) == 1) return std::string(PQgetvalue(r_, row, col), static_cast<std::size_t>(PQgetlength(r_, row, col)));
  std::size_t n = 0;
  unsigned char* raw = PQunescapeBytea(reinterpret_cast<const unsigned char*>(PQgetvalue(r_, row, col)), &n);
  if (!raw) throw Error("53200", "pg: out of memory decoding a bytea value");
  std::string out(reinterpret_cast<const char*>(raw), n);
  PQfreemem(raw);
  return out;
}

long long Result::int64(int row, int col) const {
  const std::string s = text(row, col);
  long long v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw Error("22P02", "pg: column " + std::to_string(col) + " holds '" + s.substr(0, 40) + "', not an integer");
  }
  return v;
}

double Result::float64(int row, int col) const {
  const std::string s = text(row, col);
  if (s == "NaN") return std::nan("");
  if (s == "Infinity") return HUGE_VAL;
  if (s == "-Infinity") return -HUGE_VAL;
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw Error("22P02", "pg: column " + std::to_string(col) + " holds '" + s.substr(0, 40) + "', not a number");
  }
  return v;
}

bool Result::boolean(int row, int col) const {
  const std::string s = text(row, col);
  if (s == "t" || s == "true") return true;
  if (s == "f" || s == "false") return false;
  throw Error("22P02", "pg: column " + std::to_string(col) + " holds '" + s.substr(0, 40) + "', not a boolean");
}

int Result::column(const char* name) const { return r_ ? PQfnumber(r_, name) : -1; }

// ---- Connection ----

Connection::Connection(const std::string& uri) : uri_(uri) {
  c_ = PQconnectdb(uri.c_str());
  if (!c_) throw Error("08001", "pg: out of memory opening a connection");
  if (PQstatus(c_) != CONNECTION_OK) {
    const std::string why = scrub(trim(PQerrorMessage(c_)));
    PQfinish(c_);
    c_ = nullptr;
    throw Error("08001", "cannot connect to PostgreSQL at " + redact(uri) + ": " + why);
  }
  PQsetNoticeProcessor(c_, quiet_notices, nullptr);
}

Connection::Connection(Connection&& o) noexcept : c_(o.c_), uri_(std::move(o.uri_)) { o.c_ = nullptr; }
Connection& Connection::operator=(Connection&& o) noexcept {
  if (this != &o) {
    if (c_) PQfinish(c_);
    c_ = o.c_;
    uri_ = std::move(o.uri_);
    o.c_ = nullptr;
  }
  return *this;
}
Connection::~Connection() {
  if (c_) PQfinish(c_);
}

std::string Connection::scrub(std::string message) const { return scrub_password(std::move(message), uri_); }

void Connection::fail(pg_result* r, const std::string& what) {
  std::string state, message;
  if (r) {
    const char* s = PQresultErrorField(r, PG_DIAG_SQLSTATE);
    const char* primary = PQresultErrorField(r, PG_DIAG_MESSAGE_PRIMARY);
    const char* detail = PQresultErrorField(r, PG_DIAG_MESSAGE_DETAIL);
    if (s) state = s;
    if (primary) message = primary;
    if (detail) message += std::string(" (") + detail + ")";
  }
  if (message.empty()) message = trim(c_ ? PQerrorMessage(c_) : "no connection");
  // The connection broke (the server went away or ended this session, 57P01 say): 08006 whatever the server
  // said last, so that callers see one code for "connect again".
  if (!c_ || PQstatus(c_) != CONNECTION_OK) state = "08006";
  if (r) PQclear(r);
  throw Error(state, scrub("pg " + what + (state.empty() ? "" : " [" + state + "]") + ": " + message));
}

Result Connection::exec(const std::string& sql, const std::vector<Param>& params) { return run(sql, params, 0); }
Result Connection::exec_binary(const std::string& sql, const std::vector<Param>& params) { return run(sql, params, 1); }

Result Connection::run(const std::string& sql, const std::vector<Param>& params, int result_format) {
  if (!c_) throw Error("08003", "pg: no connection");
  std::vector<const char*> values(params.size());
  std::vector<int> lengths(params.size()), formats(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Param& p = params[i];
    // libpq reads a text parameter up to its first NUL, and PostgreSQL text cannot hold one anyway: refuse it
    // rather than store a shorter text.
    if (p.kind() == Param::Kind::kText && p.value().find('\0') != std::string::npos) {
      throw Error("22021", "pg: parameter $" + std::to_string(i + 1) +
                               " holds the character U+0000, which PostgreSQL text cannot store");
    }
    values[i] = p.kind() == Param::Kind::kNull ? nullptr : p.value().data();
    lengths[i] = static_cast<int>(p.value().size());
    formats[i] = p.kind() == Param::Kind::kBinary ? 1 : 0;
  }
  pg_result* r = PQexecParams(c_, sql.c_str(), static_cast<int>(params.size()), nullptr, values.data(), lengths.data(),
                              formats.data(), result_format);
  const ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) fail(r, "query");
  return Result(r);
}

void Connection::exec_script(const std::string& sql) {
  if (!c_) throw Error("08003", "pg: no connection");
  pg_result* r = PQexec(c_, sql.c_str());
  const ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK && st != PGRES_EMPTY_QUERY) fail(r, "script");
  PQclear(r);
}

bool Connection::ok() const { return c_ && PQstatus(c_) == CONNECTION_OK; }

void Connection::reset() {
  if (!c_) throw Error("08003", "pg: no connection");
  PQreset(c_);
  if (PQstatus(c_) != CONNECTION_OK) throw Error("08001", scrub("pg: reconnecting failed: " + trim(PQerrorMessage(c_))));
}

int Connection::server_version() const { return c_ ? PQserverVersion(c_) : 0; }

// ---- Transaction and advisory locks ----

Transaction::Transaction(Connection& db, const char* begin) : db_(db) { db_.exec_script(begin); }

Transaction::~Transaction() {
  if (done_) return;
  try {
    if (db_.ok()) db_.exec_script("ROLLBACK");
  } catch (...) {
  }
}

void Transaction::commit() {
  done_ = true;  // a failed COMMIT has ended the transaction too (PostgreSQL rolls it back)
  db_.exec_script("COMMIT");
}

void advisory_lock(Connection& db, long long key) { db.exec("SELECT pg_advisory_lock($1::bigint)", {key}); }
bool try_advisory_lock(Connection& db, long long key) {
  return db.exec("SELECT pg_try_advisory_lock($1::bigint)", {key}).boolean(0, 0);
}
void advisory_unlock(Connection& db, long long key) { db.exec("SELECT pg_advisory_unlock($1::bigint)", {key}); }
void advisory_xact_lock(Connection& db, long long key) { db.exec("SELECT pg_advisory_xact_lock($1::bigint)", {key}); }

AdvisoryLock::AdvisoryLock(Connection& db, long long key) : db_(db), key_(key) { advisory_lock(db_, key_); }
AdvisoryLock::~AdvisoryLock() {
  try {
    if (db_.ok()) advisory_unlock(db_, key_);
  } catch (...) {
  }
}

// ---- URIs ----

bool is_uri(std::string_view s) { return s.rfind("postgresql://", 0) == 0 || s.rfind("postgres://", 0) == 0; }

std::string redact(const std::string& uri) {
  std::string out = uri;
  if (const std::string pw = written_password(uri); !pw.empty()) {
    const std::size_t colon = uri.find(':', uri.find("://") + 3);
    out = uri.substr(0, colon + 1) + "***" + uri.substr(colon + 1 + pw.size());
  }
  // A password given as a query parameter (?password=...&) or in key=value form (password=... ).
  for (std::size_t at = out.find("password="); at != std::string::npos; at = out.find("password=", at + 1)) {
    const std::size_t from = at + 9;
    const std::size_t to = out.find_first_of(out.find("://") != std::string::npos ? "&" : " ", from);
    out.replace(from, (to == std::string::npos ? out.size() : to) - from, "***");
  }
  return out;
}

bool parse_uri(const std::string& uri, std::string* why) {
  char* err = nullptr;
  PQconninfoOption* opts = PQconninfoParse(uri.c_str(), &err);
  if (opts) {
    PQconninfoFree(opts);
    return true;
  }
  std::string msg = err ? trim(err) : "out of memory";
  if (err) PQfreemem(err);
  if (why) *why = scrub_password(msg, uri);
  return false;
}

}  // namespace cyclo::service::pg
