#include "cyclo/service/pg_store.h"

#include <cstdio>

#include "cyclo/service/ids.h"

namespace cyclo::service {
namespace {

// Migration i takes the schema from version i to i + 1: the same steps as the SQLite store's (sqlite_store.cc),
// in PostgreSQL's types. Append only; never edit a released step.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE cams (
  id            TEXT COLLATE "C" PRIMARY KEY,
  created_at    TEXT NOT NULL,
  request       TEXT NOT NULL,
  manifest      TEXT NOT NULL,
  stl           BYTEA NOT NULL,
  dxf           BYTEA NOT NULL,
  svg           BYTEA NOT NULL,
  departure_svg BYTEA NOT NULL
);
CREATE TABLE jobs (
  id         TEXT COLLATE "C" PRIMARY KEY,
  kind       TEXT NOT NULL,
  state      TEXT NOT NULL CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  progress   DOUBLE PRECISION NOT NULL DEFAULT 0,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  request    TEXT NOT NULL,
  result     TEXT,
  error      TEXT
);
CREATE INDEX jobs_by_state ON jobs (state);
)sql",
    // 2: stored campaigns and their runs (the experimental loop).
    R"sql(
CREATE TABLE campaigns (
  id         TEXT COLLATE "C" PRIMARY KEY,
  created_at TEXT NOT NULL,
  name       TEXT NOT NULL,
  request    TEXT NOT NULL,
  harmonics  TEXT NOT NULL
);
CREATE TABLE runs (
  id          TEXT COLLATE "C" PRIMARY KEY,
  campaign_id TEXT COLLATE "C" NOT NULL REFERENCES campaigns (id),
  created_at  TEXT NOT NULL,
  kind        TEXT NOT NULL CHECK (kind IN ('baseline', 'perturbation', 'optimum', 'other')),
  hhc         TEXT NOT NULL,
  cam_id      TEXT COLLATE "C",
  vibration   TEXT NOT NULL,
  reduction   TEXT
);
CREATE INDEX runs_by_campaign ON runs (campaign_id, id);
)sql",
    // 3: stored calibrations (the rig's transfer functions) and a campaign's default calibration.
    R"sql(
CREATE TABLE calibrations (
  id          TEXT COLLATE "C" PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  created_at  TEXT NOT NULL,
  description TEXT NOT NULL,
  request     TEXT NOT NULL,
  axes        TEXT NOT NULL
);
ALTER TABLE campaigns ADD COLUMN calibration TEXT REFERENCES calibrations (name);
)sql",
    // 4: the model's prediction stored with each run; a run's cam found by its id.
    R"sql(
ALTER TABLE runs ADD COLUMN model TEXT;
CREATE INDEX runs_by_cam ON runs (cam_id);
)sql",
    // 5: the cams ordered from a campaign, in order (cam_id is not a foreign key: a deleted cam stays listed).
    R"sql(
CREATE TABLE campaign_cams (
  campaign_id TEXT COLLATE "C" NOT NULL REFERENCES campaigns (id),
  position    BIGINT NOT NULL,
  cam_id      TEXT COLLATE "C" NOT NULL,
  kind        TEXT NOT NULL CHECK (kind IN ('perturbation', 'confirmation', 'single_step')),
  detail      TEXT NOT NULL,
  created_at  TEXT NOT NULL,
  PRIMARY KEY (campaign_id, position)
);
)sql",
    // 6: a campaign's controller (closed-loop identification settings, JSON); null: the batch identification.
    R"sql(
ALTER TABLE campaigns ADD COLUMN controller TEXT;
)sql",
    // 7: each cam's 3MF package; NULL for a draft without a mesh and for cams stored before this version.
    R"sql(
ALTER TABLE cams ADD COLUMN threemf BYTEA;
)sql",
    // 8: stored aerofoils (section tables as an AeroDyn file), unique by name, never changed once stored.
    R"sql(
CREATE TABLE aerofoils (
  id          TEXT COLLATE "C" PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  created_at  TEXT NOT NULL,
  description TEXT NOT NULL,
  request     TEXT NOT NULL,
  aerodyn     TEXT NOT NULL,
  summary     TEXT NOT NULL
);
)sql",
    // 9: a cam's label and notes (editable metadata; NULL: none).
    R"sql(
ALTER TABLE cams ADD COLUMN label TEXT;
ALTER TABLE cams ADD COLUMN notes TEXT;
)sql",
    // 10: jobs in chunks (the job queue the replicas share, pg_queue.h): a job's chunk count, the replica that
    // finished it and each replica's share; one row per chunk with its lease (owner, expiry on the server's
    // clock), attempts and result.
    R"sql(
ALTER TABLE jobs ADD COLUMN chunk_count INTEGER NOT NULL DEFAULT 1;
ALTER TABLE jobs ADD COLUMN owner TEXT;
ALTER TABLE jobs ADD COLUMN replicas TEXT;
CREATE TABLE job_chunks (
  job_id           TEXT COLLATE "C" NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  idx              INTEGER NOT NULL,
  state            TEXT NOT NULL DEFAULT 'queued' CHECK (state IN ('queued', 'running', 'done', 'failed')),
  lease_owner      TEXT,
  lease_expires_at TIMESTAMPTZ,
  attempts         INTEGER NOT NULL DEFAULT 0,
  points           INTEGER,
  done_by          TEXT,
  result           TEXT,
  error            TEXT,
  PRIMARY KEY (job_id, idx)
);
CREATE INDEX job_chunks_by_state ON job_chunks (state, lease_expires_at);
)sql",
    // 11: the blade mass moment m x_g a campaign's identification fitted (JSON, with the ids of the runs it used);
    // NULL: never identified.
    R"sql(
ALTER TABLE campaigns ADD COLUMN mass_moment TEXT;
)sql",
};

json parse_stored(const std::string& text) { return text.empty() ? json() : json::parse(text); }

std::string json_or_empty(const json& j) { return j.is_null() ? std::string() : api::json_text(j); }

/// The store's error for one of PostgreSQL's.
[[noreturn]] void rethrow(const pg::Error& e) {
  if (e.unique_violation()) throw StoreConflict(e.what());
  if (e.sqlstate() == "22021") {  // U+0000 in a text (a name or description): SQLite keeps it, PostgreSQL cannot
    throw api::OperationError(api::Refusal::kUnprocessable, "invalid_value",
                              "a text of this request holds the character U+0000, which the store (PostgreSQL) cannot "
                              "hold; nothing was stored");
  }
  if (e.connection_lost())  // the server is down or unreachable (class 08): temporary; the client retries
    throw StoreUnavailable(std::string("the database cannot be reached now; retry later (") + e.what() + ")");
  if (e.sqlstate() == "53100") throw StoreFull(std::string("the disk holding the PostgreSQL database is full (") + e.what() + ")");
  throw StoreError(e.what());
}

pg::Connection connect(const std::string& uri) {
  try {
    pg::Connection c(uri);
    c.exec_script("SET client_encoding TO 'UTF8'");
    return c;
  } catch (const pg::Error& e) {
    throw StoreError(e.what());
  }
}

std::size_t cam_bytes(const CamRecord& c) {
  return c.stl.size() + c.dxf.size() + c.svg.size() + c.departure_svg.size() + c.threemf.size() + api::json_text(c.request).size() +
         api::json_text(c.manifest).size() + c.label.size() + c.notes.size();
}

/// One page of a listing, newest first: `select` is "SELECT ... FROM table", `id` its id column.
template <class Row>
auto list_page(pg::Connection& db, const std::string& select, const char* id, int limit,
               const std::optional<std::string>& before, Row&& row) {
  const std::string sql = select + (before ? std::string(" WHERE ") + id + " < $2" : "") + " ORDER BY " + id + " DESC LIMIT $1";
  std::vector<pg::Param> params{limit};
  if (before) params.emplace_back(*before);
  pg::Result r = db.exec(sql, params);
  std::vector<decltype(row(r, 0))> out;
  for (int i = 0; i < r.rows(); ++i) out.push_back(row(r, i));
  return out;
}

const char* const kCamColumns = "SELECT id, created_at, manifest, threemf IS NOT NULL, label, notes FROM cams";
CamSummary cam_row(const pg::Result& r, int i) {
  return CamSummary{r.text(i, 0), r.text(i, 1), parse_stored(r.text(i, 2)), r.boolean(i, 3), r.text(i, 4), r.text(i, 5)};
}

const char* const kCampaignColumns =
    "SELECT c.id, c.created_at, c.name, c.request, c.harmonics, "
    "(SELECT count(*) FROM runs r WHERE r.campaign_id = c.id), c.calibration, c.controller, c.mass_moment FROM campaigns c ";
CampaignRecord campaign_row(const pg::Result& r, int i) {
  CampaignRecord c{r.text(i, 0), r.text(i, 1), r.text(i, 2), parse_stored(r.text(i, 3)), parse_stored(r.text(i, 4)),
                   r.int64(i, 5)};
  if (!r.is_null(i, 6)) c.calibration = r.text(i, 6);
  if (!r.is_null(i, 7)) c.controller = parse_stored(r.text(i, 7));
  if (!r.is_null(i, 8)) c.mass_moment = parse_stored(r.text(i, 8));
  return c;
}

}  // namespace

std::unique_ptr<pg::Connection> PgStore::acquire() {
  std::unique_lock lock(mu_);
  free_.wait(lock, [&] { return !idle_.empty() || open_ < kConnections; });
  if (!idle_.empty()) {
    auto c = std::move(idle_.back());
    idle_.pop_back();
    return c;
  }
  ++open_;
  lock.unlock();
  try {
    try {
      auto c = std::make_unique<pg::Connection>(uri_);
      c->exec_script("SET client_encoding TO 'UTF8'");
      return c;
    } catch (const pg::Error& e) {
      rethrow(e);  // a server that went away since the start is unavailable, not an internal error
    }
  } catch (...) {
    lock.lock();
    --open_;
    free_.notify_one();
    throw;
  }
}

void PgStore::release(std::unique_ptr<pg::Connection> c) {
  std::lock_guard lock(mu_);
  idle_.push_back(std::move(c));
  free_.notify_one();
}

template <class F>
auto PgStore::run(F&& body) {
  // A connection of the pool for this call, given back however the call ends (a broken one is reset at its
  // next use).
  struct Lease {
    PgStore* store;
    std::unique_ptr<pg::Connection> c;
    ~Lease() { store->release(std::move(c)); }
  } lease{this, acquire()};
  pg::Connection& db = *lease.c;
  // A connection that broke (the server restarted, or ended the session) is opened again and the call run
  // once more: each call is whole transactions, so nothing of the failed attempt was kept, except when the
  // break came between a COMMIT and its answer (the retry then finds the id taken: StoreConflict). A deadlock
  // or serialisation failure (40P01, 40001: the server rolled the transaction back) is run once more too.
  for (int attempt = 0;; ++attempt) {
    try {
      if (!db.ok()) {
        db.reset();
        db.exec_script("SET client_encoding TO 'UTF8'");
      }
      return body(db);
    } catch (const pg::Error& e) {
      if (attempt == 0 && (e.connection_lost() || e.retryable())) continue;
      rethrow(e);
    }
  }
}

PgStore::PgStore(const std::string& uri) : uri_(uri), redacted_(pg::redact(uri)) {
  auto first = std::make_unique<pg::Connection>(connect(uri));
  try {
    migrate(*first);
    prepare_usage_query(*first);
  } catch (const pg::Error& e) {
    rethrow(e);
  }
  idle_.push_back(std::move(first));
  open_ = 1;
}

PgStore::~PgStore() = default;

void PgStore::migrate(pg::Connection& db) {
  pg::AdvisoryLock lock(db, kMigrationLock);  // replicas starting together: one migrates, the others wait
  db.exec_script("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  int version = 0;
  {
    pg::Result r = db.exec("SELECT version FROM schema_version");
    if (r.rows() > 0) {
      version = static_cast<int>(r.int64(0, 0));
    } else {
      db.exec("INSERT INTO schema_version (version) VALUES (0)");
    }
  }
  constexpr int kKnown = static_cast<int>(std::size(kMigrations));
  static_assert(kKnown == kSchemaVersion);
  if (version > kKnown) {
    throw StoreError("the store's schema version " + std::to_string(version) + " is newer than this binary's (" +
                     std::to_string(kKnown) + ")");
  }
  for (int v = version; v < kKnown; ++v) {
    pg::Transaction tx(db);
    db.exec_script(kMigrations[v]);
    db.exec("UPDATE schema_version SET version = $1", {v + 1});
    tx.commit();
  }
}

void PgStore::prepare_usage_query(pg::Connection& db) {
  pg::Result cols = db.exec(
      "SELECT table_name, column_name FROM information_schema.columns "
      "WHERE table_schema = current_schema() AND data_type IN ('text', 'bytea') AND table_name <> 'schema_version' "
      "ORDER BY table_name, ordinal_position");
  const auto quoted = [](const std::string& name) {
    std::string q = "\"";
    for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string sql, table, sum;
  const auto flush = [&] {
    if (table.empty()) return;
    sql += (sql.empty() ? "SELECT " : " + ") + std::string("(SELECT COALESCE(sum(") + sum + "), 0) FROM " + quoted(table) + ")";
  };
  for (int i = 0; i < cols.rows(); ++i) {
    if (cols.text(i, 0) != table) {
      flush();
      table = cols.text(i, 0);
      sum.clear();
    }
    sum += (sum.empty() ? "" : " + ") + std::string("COALESCE(octet_length(") + quoted(cols.text(i, 1)) + "), 0)";
  }
  flush();
  usage_sql_ = sql.empty() ? "SELECT 0" : sql;
}

int PgStore::schema_version() {
  return run([](pg::Connection& db) {
    pg::Result r = db.exec("SELECT version FROM schema_version");
    return r.rows() > 0 ? static_cast<int>(r.int64(0, 0)) : 0;
  });
}

void PgStore::set_quota(std::size_t bytes) { quota_ = bytes; }

std::size_t PgStore::used_bytes() {
  return run([this](pg::Connection& db) { return measure(db); });
}

std::size_t PgStore::measure(pg::Connection& db) {
  pg::Result r = db.exec(usage_sql_);
  return static_cast<std::size_t>(r.int64(0, 0));
}

void PgStore::check_quota(pg::Connection& db, std::size_t incoming) {
  const std::size_t quota = quota_;
  if (quota == 0) return;
  pg::advisory_xact_lock(db, kQuotaLock);
  const std::size_t used = measure(db);
  if (used + incoming <= quota) return;
  const auto mib = [](std::size_t b) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1 << 20));
    return std::string(buf);
  };
  throw StoreFull("the store holds " + mib(used) + " of its " + mib(quota) + " quota (--store-quota-bytes) and this needs " +
                  mib(incoming) + " more; delete cams that are no longer needed (DELETE /v1/cams/{id})");
}

void PgStore::insert_cam(pg::Connection& db, const CamRecord& c) {
  db.exec("INSERT INTO cams (id, created_at, request, manifest, stl, dxf, svg, departure_svg, threemf, label, notes) "
           "VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11)",
           {c.id, c.created_at, api::json_text(c.request), api::json_text(c.manifest), pg::Param::binary(c.stl),
            pg::Param::binary(c.dxf), pg::Param::binary(c.svg), pg::Param::binary(c.departure_svg),
            pg::Param::binary_or_null(c.threemf), pg::Param::text_or_null(c.label), pg::Param::text_or_null(c.notes)});
}

// ---- cams ----

void PgStore::put_cam(const CamRecord& c) { put_cams({c}); }

void PgStore::put_cams(const std::vector<CamRecord>& cams) {
  run([&](pg::Connection& db) {
    std::size_t bytes = 0;
    for (const auto& c : cams) bytes += cam_bytes(c);
    pg::Transaction tx(db);
    check_quota(db, bytes);
    for (const auto& c : cams) insert_cam(db, c);
    tx.commit();
  });
}

void PgStore::put_campaign_cams(const std::string& campaign_id, const std::vector<CamRecord>& cams,
                                const std::vector<CampaignCamRecord>& links) {
  run([&](pg::Connection& db) {
    std::size_t bytes = 0;
    for (const auto& c : cams) bytes += cam_bytes(c);
    for (const auto& l : links) bytes += api::json_text(l.detail).size() + 64;
    pg::Transaction tx(db);
    check_quota(db, bytes);
    // The campaign's row, locked: two replicas appending to one campaign number their entries one after the other.
    db.exec("SELECT id FROM campaigns WHERE id = $1 FOR UPDATE", {campaign_id});
    for (const auto& c : cams) insert_cam(db, c);
    long long position =
        db.exec("SELECT COALESCE(MAX(position) + 1, 0) FROM campaign_cams WHERE campaign_id = $1", {campaign_id}).int64(0, 0);
    for (const auto& l : links) {
      db.exec("INSERT INTO campaign_cams (campaign_id, position, cam_id, kind, detail, created_at) "
              "VALUES ($1, $2, $3, $4, $5, $6)",
              {campaign_id, position++, l.cam_id, l.kind, api::json_text(l.detail), l.created_at});
    }
    tx.commit();
  });
}

std::vector<CampaignCamRecord> PgStore::campaign_cams(const std::string& campaign_id) {
  return run([&](pg::Connection& db) {
    pg::Result r = db.exec(
        "SELECT l.position, l.cam_id, l.kind, l.detail, l.created_at, c.id IS NOT NULL, c.threemf IS NOT NULL "
        "FROM campaign_cams l LEFT JOIN cams c ON c.id = l.cam_id WHERE l.campaign_id = $1 ORDER BY l.position",
        {campaign_id});
    std::vector<CampaignCamRecord> out;
    for (int i = 0; i < r.rows(); ++i) {
      CampaignCamRecord c;
      c.position = r.int64(i, 0);
      c.cam_id = r.text(i, 1);
      c.kind = r.text(i, 2);
      c.detail = parse_stored(r.text(i, 3));
      c.created_at = r.text(i, 4);
      c.stored = r.boolean(i, 5);
      c.has_threemf = r.boolean(i, 6);
      out.push_back(std::move(c));
    }
    return out;
  });
}

CamDeletion PgStore::delete_cam(const std::string& id, std::string* user) {
  return run([&](pg::Connection& db) {
    pg::Transaction tx(db);
    // The cam's row locked first: a run naming it (put_run takes it FOR SHARE) waits, or has committed and is seen.
    db.exec("SELECT id FROM cams WHERE id = $1 FOR UPDATE", {id});
    pg::Result uses = db.exec("SELECT campaign_id, id FROM runs WHERE cam_id = $1 ORDER BY id LIMIT 1", {id});
    if (uses.rows() > 0) {
      if (user) *user = uses.text(0, 0) + "/" + uses.text(0, 1);
      return CamDeletion::kInUse;
    }
    const bool deleted = db.exec("DELETE FROM cams WHERE id = $1", {id}).affected() > 0;
    tx.commit();
    return deleted ? CamDeletion::kDeleted : CamDeletion::kNotFound;
  });
}

bool PgStore::set_cam_label(const std::string& id, const std::optional<std::string>& label,
                            const std::optional<std::string>& notes) {
  return run([&](pg::Connection& db) {
    pg::Transaction tx(db);
    check_quota(db, (label ? label->size() : 0) + (notes ? notes->size() : 0));
    // $2/$3 flag which of the two are set; an empty text is stored as NULL (none).
    const bool found = db.exec("UPDATE cams SET label = CASE WHEN $2::boolean THEN NULLIF($4, '') ELSE label END, "
                               "notes = CASE WHEN $3::boolean THEN NULLIF($5, '') ELSE notes END WHERE id = $1",
                               {id, label.has_value(), notes.has_value(), label.value_or(""), notes.value_or("")})
                           .affected() > 0;
    tx.commit();
    return found;
  });
}

std::optional<CamSummary> PgStore::cam(const std::string& id) {
  return run([&](pg::Connection& db) -> std::optional<CamSummary> {
    pg::Result r = db.exec(std::string(kCamColumns) + " WHERE id = $1", {id});
    if (r.rows() == 0) return std::nullopt;
    return cam_row(r, 0);
  });
}

std::optional<std::string> PgStore::cam_file(const std::string& id, CamFile which) {
  static const char* const kSql[] = {
      "SELECT stl FROM cams WHERE id = $1", "SELECT dxf FROM cams WHERE id = $1",
      "SELECT svg FROM cams WHERE id = $1", "SELECT departure_svg FROM cams WHERE id = $1",
      "SELECT threemf FROM cams WHERE id = $1"};
  return run([&](pg::Connection& db) -> std::optional<std::string> {
    pg::Result r = db.exec_binary(kSql[static_cast<int>(which)], {id});  // the bytes as stored, no hex text
    if (r.rows() == 0 || r.is_null(0, 0)) return std::nullopt;
    return r.bytes(0, 0);
  });
}

std::vector<CamSummary> PgStore::list_cams(int limit, const std::optional<std::string>& before) {
  return run([&](pg::Connection& db) { return list_page(db, kCamColumns, "id", limit, before, cam_row); });
}

long long PgStore::cam_count() {
  return run([](pg::Connection& db) { return db.exec("SELECT count(*) FROM cams").int64(0, 0); });
}

// ---- jobs ----

void PgStore::put_job(const JobRecord& j) {
  run([&](pg::Connection& db) {
    pg::Transaction tx(db);
    const std::string request = api::json_text(j.request);
    check_quota(db, request.size());
    db.exec("INSERT INTO jobs (id, kind, state, progress, created_at, updated_at, request) VALUES ($1, $2, $3, $4, $5, $6, $7)",
            {j.id, j.kind, j.state, j.progress, j.created_at, j.updated_at, request});
    tx.commit();
  });
}

void PgStore::update_job(const std::string& id, const std::string& state, double progress, const json& result,
                         const json& error) {
  run([&](pg::Connection& db) {
    const std::string result_text = json_or_empty(result);
    pg::Transaction tx(db);
    if (!result_text.empty()) check_quota(db, result_text.size());
    db.exec("UPDATE jobs SET state = $2, progress = $3, updated_at = $4, result = $5, error = $6 WHERE id = $1",
            {id, state, progress, now_rfc3339(), pg::Param::text_or_null(result_text),
             pg::Param::text_or_null(json_or_empty(error))});
    tx.commit();
  });
}

std::optional<JobRecord> PgStore::job(const std::string& id) {
  return run([&](pg::Connection& db) -> std::optional<JobRecord> {
    pg::Result r = db.exec(
        "SELECT id, kind, state, progress, created_at, updated_at, request, result, error FROM jobs WHERE id = $1", {id});
    if (r.rows() == 0) return std::nullopt;
    JobRecord j;
    j.id = r.text(0, 0);
    j.kind = r.text(0, 1);
    j.state = r.text(0, 2);
    j.progress = r.float64(0, 3);
    j.created_at = r.text(0, 4);
    j.updated_at = r.text(0, 5);
    j.request = parse_stored(r.text(0, 6));
    if (!r.is_null(0, 7)) j.result = parse_stored(r.text(0, 7));
    if (!r.is_null(0, 8)) j.error = parse_stored(r.text(0, 8));
    return j;
  });
}

std::vector<std::pair<std::string, long long>> PgStore::job_counts() {
  return run([](pg::Connection& db) {
    pg::Result r = db.exec("SELECT state, count(*) FROM jobs GROUP BY state");
    std::vector<std::pair<std::string, long long>> out;
    for (const char* st : {"queued", "running", "succeeded", "failed", "cancelled"}) {
      long long n = 0;
      for (int i = 0; i < r.rows(); ++i)
        if (r.text(i, 0) == st) n = r.int64(i, 1);
      out.emplace_back(st, n);
    }
    return out;
  });
}

// ---- campaigns ----

void PgStore::put_campaign(const CampaignRecord& c) {
  run([&](pg::Connection& db) {
    pg::Transaction tx(db);
    check_quota(db, api::json_text(c.request).size() + c.name.size());
    db.exec("INSERT INTO campaigns (id, created_at, name, request, harmonics, calibration, controller, mass_moment) "
            "VALUES ($1, $2, $3, $4, $5, $6, $7, $8)",
            {c.id, c.created_at, c.name, api::json_text(c.request), api::json_text(c.harmonics), c.calibration,
             pg::Param::text_or_null(json_or_empty(c.controller)), pg::Param::text_or_null(json_or_empty(c.mass_moment))});
    tx.commit();
  });
}

bool PgStore::set_campaign_controller(const std::string& id, const json& controller) {
  return run([&](pg::Connection& db) {
    pg::Transaction tx(db);
    const std::string text = json_or_empty(controller);
    if (!text.empty()) check_quota(db, text.size());
    const bool found =
        db.exec("UPDATE campaigns SET controller = $2 WHERE id = $1", {id, pg::Param::text_or_null(text)}).affected() > 0;
    tx.commit();
    return found;
  });
}

bool PgStore::set_campaign_mass_moment(const std::string& id, const json& mass_moment) {
  return run([&](pg::Connection& db) {
    pg::Transaction tx(db);
    const std::string text = json_or_empty(mass_moment);
    if (!text.empty()) check_quota(db, text.size());
    const bool found =
        db.exec("UPDATE campaigns SET mass_moment = $2 WHERE id = $1", {id, pg::Param::text_or_null(text)}).affected() > 0;
    tx.commit();
    return found;
  });
}

std::optional<CampaignRecord> PgStore::campaign(const std::string& id) {
  return run([&](pg::Connection& db) -> std::optional<CampaignRecord> {
    pg::Result r = db.exec(std::string(kCampaignColumns) + "WHERE c.id = $1", {id});
    if (r.rows() == 0) return std::nullopt;
    return campaign_row(r, 0);
  });
}

std::vector<CampaignRecord> PgStore::list_campaigns(int limit, const std::optional<std::string>& before) {
  return run([&](pg::Connection& db) { return list_page(db, kCampaignColumns, "c.id", limit, before, campaign_row); });
}

void PgStore::put_run(const RunRecord& r) {
  run([&](pg::Connection& db) {
    const std::string hhc = api::json_text(r.hhc), vibration = api::json_text(r.vibration),
                      reduction = json_or_empty(r.reduction), model = json_or_empty(r.model);
    pg::Transaction tx(db);
    check_quota(db, hhc.size() + vibration.size() + reduction.size() + model.size());
    // The run's cam held while the run is written, so that delete_cam sees this run or waits for it.
    if (r.cam_id) db.exec("SELECT id FROM cams WHERE id = $1 FOR SHARE", {*r.cam_id});
    db.exec("INSERT INTO runs (id, campaign_id, created_at, kind, hhc, cam_id, vibration, reduction, model) "
            "VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9)",
            {r.id, r.campaign_id, r.created_at, r.kind, hhc, r.cam_id, vibration, pg::Param::text_or_null(reduction),
             pg::Param::text_or_null(model)});
    tx.commit();
  });
}

std::vector<RunRecord> PgStore::runs_without_model() {
  return run([](pg::Connection& db) {
    pg::Result r = db.exec("SELECT id, campaign_id, hhc FROM runs WHERE model IS NULL ORDER BY id");
    std::vector<RunRecord> out;
    for (int i = 0; i < r.rows(); ++i) {
      RunRecord run;
      run.id = r.text(i, 0);
      run.campaign_id = r.text(i, 1);
      run.hhc = parse_stored(r.text(i, 2));
      out.push_back(std::move(run));
    }
    return out;
  });
}

void PgStore::set_run_model(const std::string& run_id, const json& model) {
  run([&](pg::Connection& db) { db.exec("UPDATE runs SET model = $2 WHERE id = $1", {run_id, api::json_text(model)}); });
}

bool PgStore::delete_run(const std::string& campaign_id, const std::string& run_id) {
  return run([&](pg::Connection& db) {
    return db.exec("DELETE FROM runs WHERE campaign_id = $1 AND id = $2", {campaign_id, run_id}).affected() > 0;
  });
}

std::vector<RunRecord> PgStore::runs(const std::string& campaign_id, bool with_reduction) {
  return run([&](pg::Connection& db) {
    pg::Result r = db.exec(with_reduction
                               ? "SELECT id, campaign_id, created_at, kind, hhc, cam_id, vibration, reduction, model FROM runs "
                                 "WHERE campaign_id = $1 ORDER BY id"
                               : "SELECT id, campaign_id, created_at, kind, hhc, cam_id, vibration, reduction IS NOT NULL, "
                                 "model FROM runs WHERE campaign_id = $1 ORDER BY id",
                           {campaign_id});
    std::vector<RunRecord> out;
    for (int i = 0; i < r.rows(); ++i) {
      RunRecord run;
      run.id = r.text(i, 0);
      run.campaign_id = r.text(i, 1);
      run.created_at = r.text(i, 2);
      run.kind = r.text(i, 3);
      run.hhc = parse_stored(r.text(i, 4));
      if (!r.is_null(i, 5)) run.cam_id = r.text(i, 5);
      run.vibration = parse_stored(r.text(i, 6));
      if (with_reduction) {
        if (!r.is_null(i, 7)) run.reduction = parse_stored(r.text(i, 7));
        run.reduced = !run.reduction.is_null();
      } else {
        run.reduced = r.boolean(i, 7);
      }
      if (!r.is_null(i, 8)) run.model = parse_stored(r.text(i, 8));
      out.push_back(std::move(run));
    }
    return out;
  });
}

// ---- calibrations ----

void PgStore::put_calibration(const CalibrationRecord& c) {
  run([&](pg::Connection& db) {
    const std::string request = api::json_text(c.request), axes = api::json_text(c.axes);
    pg::Transaction tx(db);
    check_quota(db, request.size() + axes.size());
    db.exec("INSERT INTO calibrations (id, name, created_at, description, request, axes) VALUES ($1, $2, $3, $4, $5, $6)",
            {c.id, c.name, c.created_at, c.description, request, axes});
    tx.commit();
  });
}

std::optional<CalibrationRecord> PgStore::calibration(const std::string& name, bool with_request) {
  return run([&](pg::Connection& db) -> std::optional<CalibrationRecord> {
    pg::Result r = db.exec(with_request
                               ? "SELECT id, name, created_at, description, axes, request FROM calibrations WHERE name = $1"
                               : "SELECT id, name, created_at, description, axes, NULL FROM calibrations WHERE name = $1",
                           {name});
    if (r.rows() == 0) return std::nullopt;
    CalibrationRecord c{r.text(0, 0), r.text(0, 1), r.text(0, 2), r.text(0, 3), json(), parse_stored(r.text(0, 4))};
    if (!r.is_null(0, 5)) c.request = parse_stored(r.text(0, 5));
    return c;
  });
}

std::vector<CalibrationRecord> PgStore::list_calibrations(int limit, const std::optional<std::string>& before) {
  return run([&](pg::Connection& db) {
    return list_page(db, "SELECT id, name, created_at, description, axes FROM calibrations", "id", limit, before,
                     [](const pg::Result& r, int i) {
                       return CalibrationRecord{r.text(i, 0), r.text(i, 1), r.text(i, 2), r.text(i, 3), json(),
                                                parse_stored(r.text(i, 4))};
                     });
  });
}

// ---- aerofoils ----

void PgStore::put_aerofoil(const AerofoilRecord& a) {
  run([&](pg::Connection& db) {
    const std::string request = api::json_text(a.request), summary = api::json_text(a.summary);
    pg::Transaction tx(db);
    check_quota(db, request.size() + a.aerodyn.size() + summary.size() + a.description.size());
    db.exec("INSERT INTO aerofoils (id, name, created_at, description, request, aerodyn, summary) "
            "VALUES ($1, $2, $3, $4, $5, $6, $7)",
            {a.id, a.name, a.created_at, a.description, request, a.aerodyn, summary});
    tx.commit();
  });
}

std::optional<AerofoilRecord> PgStore::aerofoil(const std::string& name, bool with_request) {
  return run([&](pg::Connection& db) -> std::optional<AerofoilRecord> {
    pg::Result r = db.exec(
        with_request ? "SELECT id, name, created_at, description, aerodyn, summary, request FROM aerofoils WHERE name = $1"
                     : "SELECT id, name, created_at, description, aerodyn, summary, NULL FROM aerofoils WHERE name = $1",
        {name});
    if (r.rows() == 0) return std::nullopt;
    AerofoilRecord a{r.text(0, 0), r.text(0, 1), r.text(0, 2), r.text(0, 3), json(), r.text(0, 4), parse_stored(r.text(0, 5))};
    if (!r.is_null(0, 6)) a.request = parse_stored(r.text(0, 6));
    return a;
  });
}

std::vector<AerofoilRecord> PgStore::list_aerofoils(int limit, const std::optional<std::string>& before) {
  return run([&](pg::Connection& db) {
    return list_page(db, "SELECT id, name, created_at, description, summary FROM aerofoils", "id", limit, before,
                     [](const pg::Result& r, int i) {
                       return AerofoilRecord{r.text(i, 0), r.text(i, 1), r.text(i, 2), r.text(i, 3), json(), std::string(),
                                             parse_stored(r.text(i, 4))};
                     });
  });
}

}  // namespace cyclo::service
