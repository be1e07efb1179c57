// A small RAII layer over libpq (PostgreSQL's C client library), for the PostgreSQL store and job queue.
//
//   pg::Connection db("postgresql://cyclo@db.example:5432/cyclo");
//   pg::Transaction tx(db);
//   db.exec("INSERT INTO cams (id, stl) VALUES ($1, $2)", {id, pg::Param::binary(stl)});
//   tx.commit();  // without it, the destructor rolls back
//   pg::Result r = db.exec("SELECT id, stl FROM cams WHERE id = $1", {id});
//   r.text(0, 0); r.bytes(0, 1);
//
// Every failure is a pg::Error carrying the SQLSTATE (the server's five-character code: 23505 a unique
// violation, 40001 and 40P01 a serialisation failure or deadlock to retry, 08xxx the connection) and the
// server's message. No message ever holds the connection's password: a URI's password is cut out of every
// message this layer builds or passes on, and redact() gives the URI to print.
//
// Parameters go as text (numbers printed to round-trip) or, for bytea, binary (the bytes as they are: no
// escaping, no size growth). Results come back as text, bytea columns decoded by bytes(). A text parameter
// holding U+0000 is refused (pg::Error 22021): PostgreSQL text cannot hold it, and libpq would cut it there.
//
// A Connection is one libpq connection: not for two threads at once (the store gives each call its own, from a pool).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct pg_conn;
struct pg_result;

namespace cyclo::service::pg {

/// A PostgreSQL failure: its SQLSTATE ("" when libpq gave none) and the server's (or libpq's) message.
class Error : public std::runtime_error {
 public:
  Error(std::string sqlstate, const std::string& message) : std::runtime_error(message), sqlstate_(std::move(sqlstate)) {}
  const std::string& sqlstate() const { return sqlstate_; }
  /// 23505: a UNIQUE or PRIMARY KEY constraint refused the write.
  bool unique_violation() const { return sqlstate_ == "23505"; }
  /// 40001 (serialization_failure) or 40P01 (deadlock_detected): the transaction may succeed if run again.
  bool retryable() const { return sqlstate_ == "40001" || sqlstate_ == "40P01"; }
  /// Class 08 (connection exception), or no connection at all.
  bool connection_lost() const { return sqlstate_.rfind("08", 0) == 0; }
  /// 53100 disk_full, 53200 out_of_memory, 54000 program_limit_exceeded, 53xxx insufficient resources.
  bool resources_exhausted() const { return sqlstate_.rfind("53", 0) == 0; }

 private:
  std::string sqlstate_;
};

/// One parameter of exec(): SQL NULL, text, or binary (a bytea's bytes as they are).
class Param {
 public:
  enum class Kind { kNull, kText, kBinary };
  Param() = default;  ///< NULL
  Param(std::nullopt_t) {}
  Param(std::string text) : kind_(Kind::kText), value_(std::move(text)) {}
  Param(std::string_view text) : kind_(Kind::kText), value_(text) {}
  Param(const char* text) : kind_(Kind::kText), value_(text) {}
  Param(long long v) : kind_(Kind::kText), value_(std::to_string(v)) {}
  Param(long v) : Param(static_cast<long long>(v)) {}
  Param(int v) : Param(static_cast<long long>(v)) {}
  Param(unsigned long v) : Param(static_cast<long long>(v)) {}
  Param(unsigned long long v) : Param(static_cast<long long>(v)) {}
  Param(double v);  ///< shortest text that reads back to the same double; NaN and the infinities as PostgreSQL spells them
  Param(bool v) : kind_(Kind::kText), value_(v ? "true" : "false") {}
  template <class T>
  Param(const std::optional<T>& v) : Param(v ? Param(*v) : Param()) {}
  static Param binary(std::string bytes) {
    Param p;
    p.kind_ = Kind::kBinary;
    p.value_ = std::move(bytes);
    return p;
  }
  /// NULL when `bytes` is empty, else binary: an absent file.
  static Param binary_or_null(std::string bytes) { return bytes.empty() ? Param() : binary(std::move(bytes)); }
  /// NULL when `text` is empty, else text.
  static Param text_or_null(std::string text) { return text.empty() ? Param() : Param(std::move(text)); }
  Kind kind() const { return kind_; }
  const std::string& value() const { return value_; }

 private:
  Kind kind_ = Kind::kNull;
  std::string value_;
};

/// A statement's result (rows in text format). Movable, not copyable; frees itself.
class Result {
 public:
  Result() = default;
  explicit Result(pg_result* r);
  Result(Result&&) noexcept;
  Result& operator=(Result&&) noexcept;
  ~Result();

  int rows() const;
  int columns() const;
  /// Rows a command changed (INSERT, UPDATE, DELETE, ...): libpq's command tuples; 0 when it says none.
  long long affected() const;
  bool is_null(int row, int col) const;
  /// The value's text ("" for NULL).
  std::string text(int row, int col) const;
  /// A bytea column's bytes, decoded from the server's hex text ("" for NULL).
  std::string bytes(int row, int col) const;
  /// An integer column (int2/int4/int8 or a count); throws pg::Error (22003/22P02) when it is not one.
  long long int64(int row, int col) const;
  /// A double precision / real / numeric column; throws pg::Error when it is not a number.
  double float64(int row, int col) const;
  /// A boolean column ("t" / "f").
  bool boolean(int row, int col) const;
  /// Column index by name; -1 when there is none.
  int column(const char* name) const;

 private:
  void check(int row, int col) const;
  pg_result* r_ = nullptr;
};

class Connection {
 public:
  /// Connects (a libpq URI postgresql://... or postgres://..., or a key=value string); throws pg::Error
  /// (SQLSTATE 08001) with libpq's reason, the password cut out.
  explicit Connection(const std::string& uri);
  Connection(Connection&&) noexcept;
  Connection& operator=(Connection&&) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  /// One statement with $1, $2, ... parameters (an extended-protocol query: one statement only).
  Result exec(const std::string& sql, const std::vector<Param>& params = {});
  /// The same with the results in binary format: for reading bytea (bytes() then copies them as they came,
  /// half the transfer of the hex text). text() gives a column's raw binary value; int64() and float64() do
  /// not apply.
  Result exec_binary(const std::string& sql, const std::vector<Param>& params = {});
  /// Several statements separated by ';' without parameters (simple protocol: migrations, BEGIN, ...).
  void exec_script(const std::string& sql);

  /// False once the connection broke (the server went away); reset() then tries to connect again.
  bool ok() const;
  void reset();
  /// The server's version as libpq reports it (e.g. 150018 for 15.18).
  int server_version() const;
  pg_conn* raw() { return c_; }

 private:
  Result run(const std::string& sql, const std::vector<Param>& params, int result_format);
  [[noreturn]] void fail(pg_result* r, const std::string& what);
  std::string scrub(std::string message) const;
  pg_conn* c_ = nullptr;
  std::string uri_;  ///< only to cut its password out of messages
};

/// BEGIN on construction (or the given statement, e.g. "BEGIN ISOLATION LEVEL SERIALIZABLE"); COMMIT on
/// commit(); ROLLBACK on destruction unless committed (errors from that ROLLBACK are swallowed: the
/// connection may be gone, which aborts the transaction anyway).
class Transaction {
 public:
  explicit Transaction(Connection& db, const char* begin = "BEGIN");
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Connection& db_;
  bool done_ = false;
};

/// Session-level advisory lock on `key` (pg_advisory_lock: waits), released on destruction
/// (pg_advisory_unlock) or when the connection closes.
class AdvisoryLock {
 public:
  AdvisoryLock(Connection& db, long long key);
  AdvisoryLock(const AdvisoryLock&) = delete;
  AdvisoryLock& operator=(const AdvisoryLock&) = delete;
  ~AdvisoryLock();

 private:
  Connection& db_;
  long long key_;
};

/// Takes the session-level advisory lock on `key`, waiting for it.
void advisory_lock(Connection& db, long long key);
/// Takes it if free; false when another session holds it.
bool try_advisory_lock(Connection& db, long long key);
void advisory_unlock(Connection& db, long long key);
/// Transaction-level: held until the current transaction ends (pg_advisory_xact_lock).
void advisory_xact_lock(Connection& db, long long key);

/// True for a postgresql:// or postgres:// URI.
bool is_uri(std::string_view s);
/// The URI with its password (if any) replaced by "***": what may be printed, logged or returned.
std::string redact(const std::string& uri);
/// Checks a URI's syntax with libpq's own parser (no connection); false with libpq's reason (password cut out).
bool parse_uri(const std::string& uri, std::string* why);

}  // namespace cyclo::service::pg
