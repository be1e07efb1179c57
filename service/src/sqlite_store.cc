#include "cyclo/service/sqlite_store.h"

#include <sqlite3.h>

#include <cstdio>

#include "cyclo/service/ids.h"

namespace cyclo::service {
namespace {

// Migration i takes the schema from version i to i + 1. Append only; never edit a released step.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE cams (
  id            TEXT PRIMARY KEY,
  created_at    TEXT NOT NULL,
  request       TEXT NOT NULL,
  manifest      TEXT NOT NULL,
  stl           BLOB NOT NULL,
  dxf           BLOB NOT NULL,
  svg           BLOB NOT NULL,
  departure_svg BLOB NOT NULL
);
CREATE TABLE jobs (
  id         TEXT PRIMARY KEY,
  kind       TEXT NOT NULL,
  state      TEXT NOT NULL CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  progress   REAL NOT NULL DEFAULT 0,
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
  id         TEXT PRIMARY KEY,
  created_at TEXT NOT NULL,
  name       TEXT NOT NULL,
  request    TEXT NOT NULL,
  harmonics  TEXT NOT NULL
);
CREATE TABLE runs (
  id          TEXT PRIMARY KEY,
  campaign_id TEXT NOT NULL REFERENCES campaigns (id),
  created_at  TEXT NOT NULL,
  kind        TEXT NOT NULL CHECK (kind IN ('baseline', 'perturbation', 'optimum', 'other')),
  hhc         TEXT NOT NULL,
  cam_id      TEXT,
  vibration   TEXT NOT NULL,
  reduction   TEXT
);
CREATE INDEX runs_by_campaign ON runs (campaign_id, id);
)sql",
    // 3: stored calibrations (the rig's transfer functions) and a campaign's default calibration.
    R"sql(
CREATE TABLE calibrations (
  id          TEXT PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  created_at  TEXT NOT NULL,
  description TEXT NOT NULL,
  request     TEXT NOT NULL,
  axes        TEXT NOT NULL
);
ALTER TABLE campaigns ADD COLUMN calibration TEXT REFERENCES calibrations (name);
)sql",
    // 4: the model's prediction stored with each run (reads no longer run the model); null for older runs
    // until the service has computed theirs once. Deleting cams: a run's cam is found by its id.
    R"sql(
ALTER TABLE runs ADD COLUMN model TEXT;
CREATE INDEX runs_by_cam ON runs (cam_id);
)sql",
    // 5: the cams ordered from a campaign, in order (perturbation and confirmation sets, the single step),
    // with what each is for: they stay listed with the campaign after a reload. cam_id is not a foreign key:
    // a deleted cam stays listed (as deleted) so that the campaign's history keeps which cam was which.
    R"sql(
CREATE TABLE campaign_cams (
  campaign_id TEXT NOT NULL REFERENCES campaigns (id),
  position    INTEGER NOT NULL,
  cam_id      TEXT NOT NULL,
  kind        TEXT NOT NULL CHECK (kind IN ('perturbation', 'confirmation', 'single_step')),
  detail      TEXT NOT NULL,
  created_at  TEXT NOT NULL,
  PRIMARY KEY (campaign_id, position)
);
)sql",
    // 6: a campaign's controller (closed-loop identification settings, JSON); null keeps the batch
    // identification, the default.
    R"sql(
ALTER TABLE campaigns ADD COLUMN controller TEXT;
)sql",
    // 7: each cam's 3MF package (the mesh for print preparation, stamped with the cam's id and time). NULL for a
    // draft without a mesh and for the cams stored before this version (they keep their STL).
    R"sql(
ALTER TABLE cams ADD COLUMN threemf BLOB;
)sql",
    // 8: stored aerofoils (section tables as an AeroDyn file), unique by name, never changed once stored.
    R"sql(
CREATE TABLE aerofoils (
  id          TEXT PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  created_at  TEXT NOT NULL,
  description TEXT NOT NULL,
  request     TEXT NOT NULL,
  aerodyn     TEXT NOT NULL,
  summary     TEXT NOT NULL
);
)sql",
    // 9: a cam's label and notes, the researcher's metadata about the stored cam (editable; not part of its
    // request, files or manifest). NULL: none, as for every cam stored before this version.
    R"sql(
ALTER TABLE cams ADD COLUMN label TEXT;
ALTER TABLE cams ADD COLUMN notes TEXT;
)sql",
    // 10: jobs in chunks (the job queue several replicas share; README "Scaling"): a job's chunk count, the
    // replica that finished it and each replica's share; one row per chunk with its lease (owner, expiry),
    // attempts and result. In-process jobs (this SQLite store) keep chunk_count 1 and write no chunks.
    R"sql(
ALTER TABLE jobs ADD COLUMN chunk_count INTEGER NOT NULL DEFAULT 1;
ALTER TABLE jobs ADD COLUMN owner TEXT;
ALTER TABLE jobs ADD COLUMN replicas TEXT;
CREATE TABLE job_chunks (
  job_id           TEXT NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  idx              INTEGER NOT NULL,
  state            TEXT NOT NULL DEFAULT 'queued' CHECK (state IN ('queued', 'running', 'done', 'failed')),
  lease_owner      TEXT,
  lease_expires_at TEXT,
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
    // NULL: never identified, as for every campaign stored before this version.
    R"sql(
ALTER TABLE campaigns ADD COLUMN mass_moment TEXT;
)sql",
};

class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& text(int i, const std::string& v) {
    check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& blob(int i, const std::string& v) {
    check(sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& real(int i, double v) {
    check(sqlite3_bind_double(s_, i, v));
    return *this;
  }
  Stmt& integer(int i, long long v) {
    check(sqlite3_bind_int64(s_, i, v));
    return *this;
  }
  Stmt& null(int i) {
    check(sqlite3_bind_null(s_, i));
    return *this;
  }
  /// True while there is a row.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
    return false;
  }
  std::string col_text(int i) const {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(s_, i));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s_, i))) : std::string();
  }
  bool col_null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }
  double col_real(int i) const { return sqlite3_column_double(s_, i); }
  long long col_int(int i) const { return sqlite3_column_int64(s_, i); }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
  }
  [[noreturn]] void fail(const char* what) {
    const std::string msg = std::string("sqlite ") + what + ": " + sqlite3_errmsg(db_);
    if (sqlite3_extended_errcode(db_) == SQLITE_CONSTRAINT_UNIQUE) throw StoreConflict(msg);
    if (sqlite3_errcode(db_) == SQLITE_FULL) throw StoreFull("the disk holding the store is full (" + msg + ")");
    throw StoreError(msg);
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

json parse_stored(const std::string& text) { return text.empty() ? json() : json::parse(text); }

/// One page of a listing, newest first: `select` is "SELECT ... FROM table", `id` its id column (ULIDs
/// sort by time); `before` continues after that id. `row(stmt)` makes one item. The caller holds the lock.
template <class Row>
auto list_page(sqlite3* db, const std::string& select, const char* id, int limit, const std::optional<std::string>& before,
               Row&& row) {
  const std::string sql = select + (before ? std::string(" WHERE ") + id + " < ?2" : "") + " ORDER BY " + id + " DESC LIMIT ?1";
  Stmt s(db, sql.c_str());
  s.integer(1, limit);
  if (before) s.text(2, *before);
  std::vector<decltype(row(s))> out;
  while (s.step()) out.push_back(row(s));
  return out;
}

}  // namespace

SqliteStore::SqliteStore(const std::filesystem::path& data_dir) : SqliteStore(data_dir / "cyclo.db", FileTag{}) {}

std::unique_ptr<SqliteStore> SqliteStore::open_file(const std::filesystem::path& file) {
  return std::unique_ptr<SqliteStore>(new SqliteStore(file, FileTag{}));
}

SqliteStore::SqliteStore(const std::filesystem::path& file, FileTag) : path_(file.string()) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  const std::string& path = path_;
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw StoreError("cannot open " + path + ": " + why);
  }
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
  migrate();
  // Whatever was queued or running belonged to a process that is gone: say so rather than pretend.
  Stmt s(db_,
         "UPDATE jobs SET state = 'failed', updated_at = ?1, "
         "error = '{\"code\":\"interrupted\",\"message\":\"the service stopped before the job finished\"}' "
         "WHERE state IN ('queued', 'running')");
  s.text(1, now_rfc3339()).step();
  interrupted_ = sqlite3_changes(db_);
}

SqliteStore::~SqliteStore() {
  if (db_) sqlite3_close_v2(db_);  // the last connection closing checkpoints the WAL
}

void SqliteStore::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string why = err ? err : "unknown";
    sqlite3_free(err);
    if (sqlite3_errcode(db_) == SQLITE_FULL) throw StoreFull("the disk holding the store is full (sqlite: " + why + ")");
    throw StoreError("sqlite: " + why);
  }
}

int SqliteStore::schema_version() {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT version FROM schema_version");
  return s.step() ? static_cast<int>(s.col_int(0)) : 0;
}

void SqliteStore::set_quota(std::size_t bytes) {
  std::lock_guard lock(mu_);
  quota_ = bytes;
}

std::size_t SqliteStore::used_bytes() {
  std::lock_guard lock(mu_);
  return used_bytes_locked();
}

std::size_t SqliteStore::used_bytes_locked() {
  const auto pragma = [&](const char* sql) {
    Stmt s(db_, sql);
    return s.step() ? static_cast<std::size_t>(s.col_int(0)) : std::size_t(0);
  };
  const std::size_t pages = pragma("PRAGMA page_count"), free_pages = pragma("PRAGMA freelist_count");
  return pragma("PRAGMA page_size") * (pages > free_pages ? pages - free_pages : 0);
}

void SqliteStore::check_quota(std::size_t incoming) {
  if (quota_ == 0) return;
  const std::size_t used = used_bytes_locked();
  if (used + incoming <= quota_) return;
  const auto mib = [](std::size_t b) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1 << 20));
    return std::string(buf);
  };
  throw StoreFull("the store holds " + mib(used) + " of its " + mib(quota_) + " quota (--store-quota-bytes) and this needs " +
                  mib(incoming) + " more; delete cams that are no longer needed (DELETE /v1/cams/{id})");
}

void SqliteStore::migrate() {
  exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  int version = 0;
  {
    Stmt s(db_, "SELECT version FROM schema_version");
    if (s.step()) {
      version = static_cast<int>(s.col_int(0));
    } else {
      Stmt(db_, "INSERT INTO schema_version (version) VALUES (0)").step();
    }
  }
  constexpr int kKnown = static_cast<int>(std::size(kMigrations));
  static_assert(kKnown == kSchemaVersion);
  if (version > kKnown) {
    throw StoreError("the store's schema version " + std::to_string(version) + " is newer than this binary's (" +
                     std::to_string(kKnown) + ")");
  }
  for (int v = version; v < kKnown; ++v) {
    exec("BEGIN IMMEDIATE");
    try {
      exec(kMigrations[v]);
      Stmt(db_, "UPDATE schema_version SET version = ?1").integer(1, v + 1).step();
      exec("COMMIT");
    } catch (...) {
      exec("ROLLBACK");
      throw;
    }
  }
}

void SqliteStore::insert_cam(const CamRecord& c) {
  Stmt s(db_,
       "INSERT INTO cams (id, created_at, request, manifest, stl, dxf, svg, departure_svg, threemf, label, notes) "
       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
  s.text(1, c.id)
      .text(2, c.created_at)
      .text(3, api::json_text(c.request))
      .text(4, api::json_text(c.manifest))
      .blob(5, c.stl)
      .blob(6, c.dxf)
      .blob(7, c.svg)
      .blob(8, c.departure_svg);
  if (c.threemf.empty()) s.null(9); else s.blob(9, c.threemf);
  if (c.label.empty()) s.null(10); else s.text(10, c.label);
  if (c.notes.empty()) s.null(11); else s.text(11, c.notes);
  s.step();
}

void SqliteStore::transaction(const std::function<void()>& body) {
  exec("BEGIN IMMEDIATE");
  try {
    body();
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

namespace {
std::size_t cam_bytes(const CamRecord& c) {
  return c.stl.size() + c.dxf.size() + c.svg.size() + c.departure_svg.size() + c.threemf.size() + api::json_text(c.request).size() +
         api::json_text(c.manifest).size() + c.label.size() + c.notes.size();
}
}  // namespace

void SqliteStore::put_cam(const CamRecord& c) {
  std::lock_guard lock(mu_);
  check_quota(cam_bytes(c));
  transaction([&] { insert_cam(c); });
}

void SqliteStore::put_cams(const std::vector<CamRecord>& cams) {
  std::lock_guard lock(mu_);
  std::size_t bytes = 0;
  for (const auto& c : cams) bytes += cam_bytes(c);
  check_quota(bytes);
  transaction([&] {
    for (const auto& c : cams) insert_cam(c);
  });
}

void SqliteStore::put_campaign_cams(const std::string& campaign_id, const std::vector<CamRecord>& cams,
                              const std::vector<CampaignCamRecord>& links) {
  std::lock_guard lock(mu_);
  std::size_t bytes = 0;
  for (const auto& c : cams) bytes += cam_bytes(c);
  for (const auto& l : links) bytes += api::json_text(l.detail).size() + 64;
  check_quota(bytes);
  transaction([&] {
    for (const auto& c : cams) insert_cam(c);
    long long position = 0;
    {
      Stmt s(db_, "SELECT COALESCE(MAX(position) + 1, 0) FROM campaign_cams WHERE campaign_id = ?1");
      s.text(1, campaign_id);
      if (s.step()) position = s.col_int(0);
    }
    for (const auto& l : links) {
      Stmt(db_, "INSERT INTO campaign_cams (campaign_id, position, cam_id, kind, detail, created_at) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
          .text(1, campaign_id).integer(2, position++).text(3, l.cam_id).text(4, l.kind)
          .text(5, api::json_text(l.detail)).text(6, l.created_at).step();
    }
  });
}

std::vector<CampaignCamRecord> SqliteStore::campaign_cams(const std::string& campaign_id) {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT l.position, l.cam_id, l.kind, l.detail, l.created_at, c.id IS NOT NULL, c.threemf IS NOT NULL "
              "FROM campaign_cams l "
              "LEFT JOIN cams c ON c.id = l.cam_id WHERE l.campaign_id = ?1 ORDER BY l.position");
  s.text(1, campaign_id);
  std::vector<CampaignCamRecord> out;
  while (s.step()) {
    CampaignCamRecord r;
    r.position = s.col_int(0);
    r.cam_id = s.col_text(1);
    r.kind = s.col_text(2);
    r.detail = parse_stored(s.col_text(3));
    r.created_at = s.col_text(4);
    r.stored = s.col_int(5) != 0;
    r.has_threemf = s.col_int(6) != 0;
    out.push_back(std::move(r));
  }
  return out;
}

CamDeletion SqliteStore::delete_cam(const std::string& id, std::string* user) {
  std::lock_guard lock(mu_);
  CamDeletion result = CamDeletion::kNotFound;
  transaction([&] {
    Stmt uses(db_, "SELECT campaign_id, id FROM runs WHERE cam_id = ?1 LIMIT 1");
    uses.text(1, id);
    if (uses.step()) {
      if (user) *user = uses.col_text(0) + "/" + uses.col_text(1);
      result = CamDeletion::kInUse;
      return;
    }
    Stmt(db_, "DELETE FROM cams WHERE id = ?1").text(1, id).step();
    result = sqlite3_changes(db_) > 0 ? CamDeletion::kDeleted : CamDeletion::kNotFound;
  });
  return result;
}

namespace {
const char* const kCamColumns = "SELECT id, created_at, manifest, threemf IS NOT NULL, label, notes FROM cams";
CamSummary cam_row(const Stmt& s) {
  return CamSummary{s.col_text(0), s.col_text(1), parse_stored(s.col_text(2)), s.col_int(3) != 0, s.col_text(4), s.col_text(5)};
}
}  // namespace

bool SqliteStore::set_cam_label(const std::string& id, const std::optional<std::string>& label,
                          const std::optional<std::string>& notes) {
  std::lock_guard lock(mu_);
  check_quota((label ? label->size() : 0) + (notes ? notes->size() : 0));
  bool found = false;
  transaction([&] {
    // ?2/?3 flag which of the two are set; an empty text is stored as NULL (none).
    Stmt s(db_, "UPDATE cams SET label = CASE WHEN ?2 THEN NULLIF(?4, '') ELSE label END, "
                "notes = CASE WHEN ?3 THEN NULLIF(?5, '') ELSE notes END WHERE id = ?1");
    s.text(1, id).integer(2, label ? 1 : 0).integer(3, notes ? 1 : 0).text(4, label.value_or("")).text(5, notes.value_or(""));
    s.step();
    found = sqlite3_changes(db_) > 0;
  });
  return found;
}

std::optional<CamSummary> SqliteStore::cam(const std::string& id) {
  std::lock_guard lock(mu_);
  Stmt s(db_, (std::string(kCamColumns) + " WHERE id = ?1").c_str());
  s.text(1, id);
  if (!s.step()) return std::nullopt;
  return cam_row(s);
}

std::optional<std::string> SqliteStore::cam_file(const std::string& id, CamFile which) {
  static const char* const kSql[] = {
      "SELECT stl FROM cams WHERE id = ?1", "SELECT dxf FROM cams WHERE id = ?1",
      "SELECT svg FROM cams WHERE id = ?1", "SELECT departure_svg FROM cams WHERE id = ?1",
      "SELECT threemf FROM cams WHERE id = ?1"};
  std::lock_guard lock(mu_);
  Stmt s(db_, kSql[static_cast<int>(which)]);
  s.text(1, id);
  if (!s.step() || s.col_null(0)) return std::nullopt;
  return s.col_text(0);
}

std::vector<CamSummary> SqliteStore::list_cams(int limit, const std::optional<std::string>& before) {
  std::lock_guard lock(mu_);
  return list_page(db_, kCamColumns, "id", limit, before, cam_row);
}

long long SqliteStore::cam_count() {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT count(*) FROM cams");
  return s.step() ? s.col_int(0) : 0;
}

void SqliteStore::put_job(const JobRecord& j) {
  std::lock_guard lock(mu_);
  check_quota(api::json_text(j.request).size());
  Stmt(db_,
       "INSERT INTO jobs (id, kind, state, progress, created_at, updated_at, request) "
       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
      .text(1, j.id)
      .text(2, j.kind)
      .text(3, j.state)
      .real(4, j.progress)
      .text(5, j.created_at)
      .text(6, j.updated_at)
      .text(7, api::json_text(j.request))
      .step();
}

void SqliteStore::update_job(const std::string& id, const std::string& state, double progress, const json& result,
                       const json& error) {
  std::lock_guard lock(mu_);
  const std::string result_text = result.is_null() ? std::string() : api::json_text(result);
  if (!result_text.empty()) check_quota(result_text.size());
  Stmt s(db_, "UPDATE jobs SET state = ?2, progress = ?3, updated_at = ?4, result = ?5, error = ?6 WHERE id = ?1");
  s.text(1, id).text(2, state).real(3, progress).text(4, now_rfc3339());
  if (result.is_null()) s.null(5); else s.text(5, result_text);
  if (error.is_null()) s.null(6); else s.text(6, api::json_text(error));
  s.step();
}

std::optional<JobRecord> SqliteStore::job(const std::string& id) {
  std::lock_guard lock(mu_);
  Stmt s(db_,
         "SELECT id, kind, state, progress, created_at, updated_at, request, result, error FROM jobs WHERE id = ?1");
  s.text(1, id);
  if (!s.step()) return std::nullopt;
  JobRecord j;
  j.id = s.col_text(0);
  j.kind = s.col_text(1);
  j.state = s.col_text(2);
  j.progress = s.col_real(3);
  j.created_at = s.col_text(4);
  j.updated_at = s.col_text(5);
  j.request = parse_stored(s.col_text(6));
  if (!s.col_null(7)) j.result = parse_stored(s.col_text(7));
  if (!s.col_null(8)) j.error = parse_stored(s.col_text(8));
  return j;
}

std::vector<std::pair<std::string, long long>> SqliteStore::job_counts() {
  std::lock_guard lock(mu_);
  std::vector<std::pair<std::string, long long>> out;
  for (const char* st : {"queued", "running", "succeeded", "failed", "cancelled"}) {
    Stmt s(db_, "SELECT count(*) FROM jobs WHERE state = ?1");
    s.text(1, st);
    out.emplace_back(st, s.step() ? s.col_int(0) : 0);
  }
  return out;
}

// ---- campaigns ----

namespace {
const char* const kCampaignColumns =
    "SELECT c.id, c.created_at, c.name, c.request, c.harmonics, "
    "(SELECT count(*) FROM runs r WHERE r.campaign_id = c.id), c.calibration, c.controller, c.mass_moment FROM campaigns c ";

CampaignRecord campaign_row(const Stmt& s) {
  CampaignRecord c{s.col_text(0), s.col_text(1), s.col_text(2), parse_stored(s.col_text(3)), parse_stored(s.col_text(4)),
                   s.col_int(5)};
  if (!s.col_null(6)) c.calibration = s.col_text(6);
  if (!s.col_null(7)) c.controller = parse_stored(s.col_text(7));
  if (!s.col_null(8)) c.mass_moment = parse_stored(s.col_text(8));
  return c;
}
}  // namespace

void SqliteStore::put_campaign(const CampaignRecord& c) {
  std::lock_guard lock(mu_);
  check_quota(api::json_text(c.request).size() + c.name.size());
  transaction([&] {
    Stmt s(db_, "INSERT INTO campaigns (id, created_at, name, request, harmonics, calibration, controller, mass_moment) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    s.text(1, c.id).text(2, c.created_at).text(3, c.name).text(4, api::json_text(c.request)).text(5, api::json_text(c.harmonics));
    if (c.calibration) s.text(6, *c.calibration); else s.null(6);
    if (!c.controller.is_null()) s.text(7, api::json_text(c.controller)); else s.null(7);
    if (!c.mass_moment.is_null()) s.text(8, api::json_text(c.mass_moment)); else s.null(8);
    s.step();
  });
}

bool SqliteStore::set_campaign_controller(const std::string& id, const json& controller) {
  std::lock_guard lock(mu_);
  if (!controller.is_null()) check_quota(api::json_text(controller).size());
  bool found = false;
  transaction([&] {
    Stmt s(db_, "UPDATE campaigns SET controller = ?2 WHERE id = ?1");
    s.text(1, id);
    if (!controller.is_null()) s.text(2, api::json_text(controller)); else s.null(2);
    s.step();
    found = sqlite3_changes(db_) > 0;
  });
  return found;
}

bool SqliteStore::set_campaign_mass_moment(const std::string& id, const json& mass_moment) {
  std::lock_guard lock(mu_);
  if (!mass_moment.is_null()) check_quota(api::json_text(mass_moment).size());
  bool found = false;
  transaction([&] {
    Stmt s(db_, "UPDATE campaigns SET mass_moment = ?2 WHERE id = ?1");
    s.text(1, id);
    if (!mass_moment.is_null()) s.text(2, api::json_text(mass_moment)); else s.null(2);
    s.step();
    found = sqlite3_changes(db_) > 0;
  });
  return found;
}

std::optional<CampaignRecord> SqliteStore::campaign(const std::string& id) {
  std::lock_guard lock(mu_);
  Stmt s(db_, (std::string(kCampaignColumns) + "WHERE c.id = ?1").c_str());
  s.text(1, id);
  if (!s.step()) return std::nullopt;
  return campaign_row(s);
}

std::vector<CampaignRecord> SqliteStore::list_campaigns(int limit, const std::optional<std::string>& before) {
  std::lock_guard lock(mu_);
  return list_page(db_, kCampaignColumns, "c.id", limit, before, campaign_row);
}

void SqliteStore::put_run(const RunRecord& r) {
  std::lock_guard lock(mu_);
  const std::string hhc = api::json_text(r.hhc), vibration = api::json_text(r.vibration),
                    reduction = r.reduction.is_null() ? std::string() : api::json_text(r.reduction),
                    model = r.model.is_null() ? std::string() : api::json_text(r.model);
  check_quota(hhc.size() + vibration.size() + reduction.size() + model.size());
  transaction([&] {
    Stmt s(db_,
           "INSERT INTO runs (id, campaign_id, created_at, kind, hhc, cam_id, vibration, reduction, model) "
           "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
    s.text(1, r.id).text(2, r.campaign_id).text(3, r.created_at).text(4, r.kind).text(5, hhc);
    if (r.cam_id) s.text(6, *r.cam_id); else s.null(6);
    s.text(7, vibration);
    if (reduction.empty()) s.null(8); else s.text(8, reduction);
    if (model.empty()) s.null(9); else s.text(9, model);
    s.step();
  });
}

std::vector<RunRecord> SqliteStore::runs_without_model() {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT id, campaign_id, hhc FROM runs WHERE model IS NULL ORDER BY id");
  std::vector<RunRecord> out;
  while (s.step()) {
    RunRecord r;
    r.id = s.col_text(0);
    r.campaign_id = s.col_text(1);
    r.hhc = parse_stored(s.col_text(2));
    out.push_back(std::move(r));
  }
  return out;
}

void SqliteStore::set_run_model(const std::string& run_id, const json& model) {
  std::lock_guard lock(mu_);
  Stmt(db_, "UPDATE runs SET model = ?2 WHERE id = ?1").text(1, run_id).text(2, api::json_text(model)).step();
}

bool SqliteStore::delete_run(const std::string& campaign_id, const std::string& run_id) {
  std::lock_guard lock(mu_);
  bool removed = false;
  transaction([&] {
    Stmt(db_, "DELETE FROM runs WHERE campaign_id = ?1 AND id = ?2").text(1, campaign_id).text(2, run_id).step();
    removed = sqlite3_changes(db_) > 0;
  });
  return removed;
}

std::vector<RunRecord> SqliteStore::runs(const std::string& campaign_id, bool with_reduction) {
  std::lock_guard lock(mu_);
  Stmt s(db_, with_reduction
                  ? "SELECT id, campaign_id, created_at, kind, hhc, cam_id, vibration, reduction, model FROM runs "
                    "WHERE campaign_id = ?1 ORDER BY id"
                  : "SELECT id, campaign_id, created_at, kind, hhc, cam_id, vibration, reduction IS NOT NULL, model "
                    "FROM runs WHERE campaign_id = ?1 ORDER BY id");
  s.text(1, campaign_id);
  std::vector<RunRecord> out;
  while (s.step()) {
    RunRecord r;
    r.id = s.col_text(0);
    r.campaign_id = s.col_text(1);
    r.created_at = s.col_text(2);
    r.kind = s.col_text(3);
    r.hhc = parse_stored(s.col_text(4));
    if (!s.col_null(5)) r.cam_id = s.col_text(5);
    r.vibration = parse_stored(s.col_text(6));
    if (with_reduction) {
      if (!s.col_null(7)) r.reduction = parse_stored(s.col_text(7));
      r.reduced = !r.reduction.is_null();
    } else {
      r.reduced = s.col_int(7) != 0;
    }
    if (!s.col_null(8)) r.model = parse_stored(s.col_text(8));
    out.push_back(std::move(r));
  }
  return out;
}

// ---- calibrations ----

void SqliteStore::put_calibration(const CalibrationRecord& c) {
  std::lock_guard lock(mu_);
  check_quota(api::json_text(c.request).size() + api::json_text(c.axes).size());
  transaction([&] {
    Stmt(db_, "INSERT INTO calibrations (id, name, created_at, description, request, axes) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .text(1, c.id)
        .text(2, c.name)
        .text(3, c.created_at)
        .text(4, c.description)
        .text(5, api::json_text(c.request))
        .text(6, api::json_text(c.axes))
        .step();
  });
}

std::optional<CalibrationRecord> SqliteStore::calibration(const std::string& name, bool with_request) {
  std::lock_guard lock(mu_);
  Stmt s(db_, with_request ? "SELECT id, name, created_at, description, axes, request FROM calibrations WHERE name = ?1"
                           : "SELECT id, name, created_at, description, axes, NULL FROM calibrations WHERE name = ?1");
  s.text(1, name);
  if (!s.step()) return std::nullopt;
  CalibrationRecord c{s.col_text(0), s.col_text(1), s.col_text(2), s.col_text(3), json(), parse_stored(s.col_text(4))};
  if (!s.col_null(5)) c.request = parse_stored(s.col_text(5));
  return c;
}

std::vector<CalibrationRecord> SqliteStore::list_calibrations(int limit, const std::optional<std::string>& before) {
  std::lock_guard lock(mu_);
  return list_page(db_, "SELECT id, name, created_at, description, axes FROM calibrations", "id", limit, before, [](const Stmt& s) {
    return CalibrationRecord{s.col_text(0), s.col_text(1), s.col_text(2), s.col_text(3), json(), parse_stored(s.col_text(4))};
  });
}

// ---- aerofoils ----

void SqliteStore::put_aerofoil(const AerofoilRecord& a) {
  std::lock_guard lock(mu_);
  const std::string request = api::json_text(a.request), summary = api::json_text(a.summary);
  check_quota(request.size() + a.aerodyn.size() + summary.size() + a.description.size());
  transaction([&] {
    Stmt(db_, "INSERT INTO aerofoils (id, name, created_at, description, request, aerodyn, summary) "
              "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
        .text(1, a.id).text(2, a.name).text(3, a.created_at).text(4, a.description).text(5, request)
        .text(6, a.aerodyn).text(7, summary).step();
  });
}

std::optional<AerofoilRecord> SqliteStore::aerofoil(const std::string& name, bool with_request) {
  std::lock_guard lock(mu_);
  Stmt s(db_, with_request ? "SELECT id, name, created_at, description, aerodyn, summary, request FROM aerofoils WHERE name = ?1"
                           : "SELECT id, name, created_at, description, aerodyn, summary, NULL FROM aerofoils WHERE name = ?1");
  s.text(1, name);
  if (!s.step()) return std::nullopt;
  AerofoilRecord a{s.col_text(0), s.col_text(1), s.col_text(2), s.col_text(3), json(), s.col_text(4), parse_stored(s.col_text(5))};
  if (!s.col_null(6)) a.request = parse_stored(s.col_text(6));
  return a;
}

std::vector<AerofoilRecord> SqliteStore::list_aerofoils(int limit, const std::optional<std::string>& before) {
  std::lock_guard lock(mu_);
  return list_page(db_, "SELECT id, name, created_at, description, summary FROM aerofoils", "id", limit, before, [](const Stmt& s) {
    return AerofoilRecord{s.col_text(0), s.col_text(1), s.col_text(2), s.col_text(3), json(), std::string(), parse_stored(s.col_text(4))};
  });
}

}  // namespace cyclo::service
