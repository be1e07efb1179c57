// Unit tests of the service's pieces that need no socket: flags and environment, ids, tokens, store; and routes that
// need a store the HTTP API cannot make (a cam stored before its manifest carried loads), over a loopback socket.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "cyclo/service/auth.h"
#include "cyclo/service/config.h"
#include "cyclo/service/ids.h"
#include "cyclo/service/problem.h"
#include "cyclo/service/sqlite_store.h"
#include "cyclo/service/server.h"
#include "cyclo/service/store.h"
#include "cyclo/hhc/response.h"
#include "http_get.h"

namespace cyclo::service {
namespace {

using test_http::http_get;

std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("cyclo-service-test-" + name + "-" + new_ulid());
  std::filesystem::create_directories(p);
  return p;
}

EnvLookup env_of(std::map<std::string, std::string> m) {
  return [m](const std::string& k) -> std::optional<std::string> {
    auto it = m.find(k);
    return it == m.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
}

TEST(Config, DefaultsThenEnvironmentThenFlags) {
  Config c;
  std::string why;
  ASSERT_TRUE(parse_config({}, env_of({}), c, &why)) << why;
  EXPECT_EQ(c.bind, "127.0.0.1");
  EXPECT_EQ(c.port, 8080);
  EXPECT_EQ(c.data_dir, "./data");
  EXPECT_EQ(c.max_body_bytes, 16u << 20);
  EXPECT_GE(c.threads, 1);
  EXPECT_FALSE(c.open_reads);

  ASSERT_TRUE(parse_config({"--port=9000", "--threads", "3"}, env_of({{"CYCLO_PORT", "7000"}, {"CYCLO_DATA_DIR", "/d"},
                                                                      {"CYCLO_OPEN_READS", "yes"}}),
                           c, &why))
      << why;
  EXPECT_EQ(c.port, 9000);  // flag over environment
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.data_dir, "/d");
  EXPECT_TRUE(c.open_reads);
}

TEST(Config, RejectsWhatItCannotUse) {
  Config c;
  std::string why;
  EXPECT_FALSE(parse_config({"--colour", "red"}, env_of({}), c, &why));
  EXPECT_NE(why.find("unknown flag '--colour'"), std::string::npos);
  EXPECT_FALSE(parse_config({"--port", "http"}, env_of({}), c, &why));
  EXPECT_FALSE(parse_config({"--port", "70000"}, env_of({}), c, &why));
  EXPECT_FALSE(parse_config({"--threads"}, env_of({}), c, &why));
  EXPECT_FALSE(parse_config({}, env_of({{"CYCLO_MAX_BODY_BYTES", "-1"}}), c, &why));
  EXPECT_NE(why.find("CYCLO_MAX_BODY_BYTES"), std::string::npos);
  EXPECT_FALSE(parse_config({"--open-reads=maybe"}, env_of({}), c, &why));
}

TEST(Config, HelpNamesEveryFlagAndVariable) {
  const std::string help = usage_text();
  for (const char* f : {"--bind", "--port", "--threads", "--data-dir", "--max-body-bytes", "--max-queue",
                        "--tokens-file", "--open-reads", "CYCLO_BIND", "CYCLO_TOKENS_FILE", "CYCLO_OPEN_READS",
                        "--request-deadline-s", "CYCLO_REQUEST_DEADLINE_S", "--request-max-evaluations",
                        "--job-deadline-s", "--header-timeout-s", "--read-timeout-s", "--max-connections-per-address",
                        "--store-quota-bytes", "CYCLO_STORE_QUOTA_BYTES", "--max-cam-triangles", "--max-cam-bytes"})
    EXPECT_NE(help.find(f), std::string::npos) << f;
}

// Issue 16: --database / CYCLO_DATABASE. Unset is SQLite in the data directory (as before); sqlite:PATH and
// PostgreSQL URIs are taken; anything else stops the start with the reason, and a password in it never shows.
TEST(Config, DatabaseIsSqliteByDefaultOrASqlitePathOrAPostgresUri) {
  Config c;
  std::string why;
  ASSERT_TRUE(parse_config({}, env_of({}), c, &why)) << why;
  EXPECT_EQ(c.database, "");
  ASSERT_TRUE(parse_config({}, env_of({{"CYCLO_DATABASE", "postgresql://cyclo:pw@db:5432/cyclo"}}), c, &why)) << why;
  EXPECT_EQ(c.database, "postgresql://cyclo:pw@db:5432/cyclo");
  ASSERT_TRUE(parse_config({"--database", "sqlite:/var/lib/cyclo/cyclo.db"},
                           env_of({{"CYCLO_DATABASE", "postgresql://db/cyclo"}}), c, &why))
      << why;
  EXPECT_EQ(c.database, "sqlite:/var/lib/cyclo/cyclo.db");  // the flag over the variable
  ASSERT_TRUE(parse_config({"--database=postgres://db/cyclo?sslmode=require"}, env_of({}), c, &why)) << why;
  const std::string secret = "s3cr3t";
  const std::vector<std::string> bads = {"mysql://cyclo:" + secret + "@db/cyclo",
                                         "postgresql://cyclo:" + secret + "@db/cyclo?sslmod=on", "sqlite:", "cyclo.db"};
  for (const std::string& bad : bads) {
    EXPECT_FALSE(parse_config({"--database", bad}, env_of({}), c, &why)) << bad;
    EXPECT_NE(why.find("--database"), std::string::npos) << why;
    EXPECT_EQ(why.find(secret), std::string::npos) << why;
  }
  EXPECT_FALSE(parse_config({}, env_of({{"CYCLO_DATABASE", "postgresql://u:" + secret + "@h/d?x=1"}}), c, &why));
  EXPECT_EQ(why.find(secret), std::string::npos) << why;
  EXPECT_NE(usage_text().find("--database"), std::string::npos);
  EXPECT_NE(usage_text().find("CYCLO_DATABASE"), std::string::npos);
}

// The limits of issue 10: documented defaults, each settable by flag and environment, nonsense refused.
TEST(Config, LimitsHaveDefaultsFlagsAndVariables) {
  Config c;
  std::string why;
  ASSERT_TRUE(parse_config({}, env_of({}), c, &why)) << why;
  EXPECT_EQ(c.request_deadline_s, 30);
  EXPECT_EQ(c.request_max_evaluations, 5000);
  EXPECT_EQ(c.job_deadline_s, 3600);
  EXPECT_EQ(c.header_timeout_s, 10);
  EXPECT_EQ(c.read_timeout_s, 60);
  EXPECT_EQ(c.max_connections_per_address, 16);
  EXPECT_EQ(c.store_quota_bytes, std::size_t(2) << 30);
  EXPECT_EQ(c.limits.max_cam_triangles, 75000);
  EXPECT_EQ(c.limits.max_cam_bytes, 5u << 20);
  ASSERT_TRUE(parse_config({"--request-deadline-s", "5", "--store-quota-bytes=10485760", "--max-cam-triangles", "2000"},
                           env_of({{"CYCLO_JOB_DEADLINE_S", "60"}, {"CYCLO_MAX_CONNECTIONS_PER_ADDRESS", "4"},
                                   {"CYCLO_HEADER_TIMEOUT_S", "3"}}),
                           c, &why))
      << why;
  EXPECT_EQ(c.request_deadline_s, 5);
  EXPECT_EQ(c.store_quota_bytes, 10485760u);
  EXPECT_EQ(c.limits.max_cam_triangles, 2000);
  EXPECT_EQ(c.job_deadline_s, 60);
  EXPECT_EQ(c.max_connections_per_address, 4);
  EXPECT_EQ(c.header_timeout_s, 3);
  for (const auto& bad : std::vector<std::vector<std::string>>{{"--request-deadline-s", "0"},
                                                               {"--header-timeout-s", "20", "--read-timeout-s", "10"},
                                                               {"--max-connections-per-address", "0"},
                                                               {"--store-quota-bytes", "1000"}}) {
    EXPECT_FALSE(parse_config(bad, env_of({}), c, &why)) << bad[0];
    EXPECT_NE(why.find(bad[0].substr(0, 8)), std::string::npos) << why;
  }
}

TEST(Ids, UlidsAreValidUniqueAndSortByTime) {
  std::set<std::string> seen;
  std::string last;
  for (int i = 0; i < 2000; ++i) {
    const std::string id = new_ulid();
    ASSERT_TRUE(is_ulid(id)) << id;
    ASSERT_TRUE(seen.insert(id).second);
    ASSERT_LT(last, id) << "monotonic within the process";
    last = id;
  }
  for (const char* bad : {"", "01ARZ3NDEKTSV4RRFFQ69G5FA", "01ARZ3NDEKTSV4RRFFQ69G5FAVX", "01arz3ndektsv4rrffq69g5fav",
                          "01ARZ3NDEKTSV4RRFFQ69G5FAI", "../../../../etc/passwd0000", "81ARZ3NDEKTSV4RRFFQ69G5FAV"})
    EXPECT_FALSE(is_ulid(bad)) << bad;
}

TEST(Tokens, FileFormatAndBearerHeader) {
  const auto dir = temp_dir("tokens");
  const auto file = (dir / "tokens").string();
  std::ofstream(file) << "# comment\n\n0123456789abcdef-write write\r\n0123456789abcdef-read  read\n";
  TokenTable t;
  std::string why;
  ASSERT_TRUE(t.load(file, &why)) << why;
  EXPECT_EQ(t.size(), 2u);
  ASSERT_NE(t.find("0123456789abcdef-write"), nullptr);
  EXPECT_EQ(*t.find("0123456789abcdef-write"), Scope::kWrite);
  EXPECT_EQ(*t.find("0123456789abcdef-read"), Scope::kRead);
  EXPECT_EQ(t.find("nope"), nullptr);
  EXPECT_EQ(bearer_token("Bearer abc"), "abc");
  EXPECT_EQ(bearer_token("bearer  abc "), "abc");
  EXPECT_EQ(bearer_token("Basic abc"), "");

  std::ofstream(file) << "short write\n";
  EXPECT_FALSE(t.load(file, &why));
  EXPECT_NE(why.find(":1:"), std::string::npos) << why;
  std::ofstream(file) << "0123456789abcdef admin\n";
  EXPECT_FALSE(t.load(file, &why));
  // A token twice is refused whatever the scopes (issue 10: the second line used to win silently).
  std::ofstream(file) << "0123456789abcdef-write write\n0123456789abcdef-read read\n0123456789abcdef-write read\n";
  EXPECT_FALSE(t.load(file, &why));
  EXPECT_NE(why.find(":3: this token is listed already on line 1"), std::string::npos) << why;
  std::ofstream(file) << "0123456789abcdef-write write\n0123456789abcdef-write write\n";
  EXPECT_FALSE(t.load(file, &why));
  std::filesystem::remove_all(dir);
}

TEST(Problems, OneMappingNoInternalsInA500) {
  const auto p = map_exception(std::make_exception_ptr(std::runtime_error("secret /path/to/file")), "REQ1");
  EXPECT_EQ(p.status, 500);
  EXPECT_EQ(p.body["code"], "internal");
  EXPECT_EQ(p.body.dump().find("secret"), std::string::npos);
  EXPECT_NE(p.body["detail"].get<std::string>().find("REQ1"), std::string::npos);

  const auto f = map_exception(std::make_exception_ptr(api::FieldError("out_of_range", "/a/b", "x", "y")), "R");
  EXPECT_EQ(f.status, 422);
  EXPECT_EQ(f.body["pointer"], "/a/b");
  EXPECT_EQ(f.body["errors"][0]["code"], "out_of_range");
  EXPECT_EQ(map_exception(std::make_exception_ptr(api::FieldError("invalid_json", "", "x", "y")), "R").status, 400);

  HttpError busy(503, "overloaded", "busy");
  busy.retry_after_s = 1;
  const auto b = map_exception(std::make_exception_ptr(busy), "R");
  EXPECT_EQ(b.status, 503);
  EXPECT_EQ(b.retry_after_s, 1);

  // Issue 10's new outcomes, each with its status and code.
  const auto deep = map_exception(std::make_exception_ptr(api::TooDeep(api::kMaxJsonDepth, 65)), "R");
  EXPECT_EQ(deep.status, 400);
  EXPECT_EQ(deep.body["code"], "too_deep");
  EXPECT_EQ(deep.body["limit"], api::kMaxJsonDepth);
  const auto full = map_exception(std::make_exception_ptr(StoreFull("no room")), "R");
  EXPECT_EQ(full.status, 507);
  EXPECT_EQ(full.body["code"], "store_full");
  const auto stopped = map_exception(std::make_exception_ptr(hhc::Interrupted(hhc::Interrupted::Reason::kDeadline, 7)), "R");
  EXPECT_EQ(stopped.status, 422);
  EXPECT_EQ(stopped.body["code"], "too_much_work");
  EXPECT_EQ(map_exception(std::make_exception_ptr(ClientGone()), "R").status, 499);
  // A problem whose detail holds bytes that are not UTF-8 (a path) still becomes JSON text.
  const auto path = map_exception(std::make_exception_ptr(HttpError(404, "not_found", "no resource at /\xff\xc0")), "R");
  EXPECT_NE(api::json_text(path.body).find("no resource at /\xEF\xBF\xBD\xEF\xBF\xBD"), std::string::npos);
  EXPECT_NO_THROW(api::parse_json(api::json_text(path.body)));
}

TEST(Store, MigratesCamsAtomicallyAndMarksInterruptedJobs) {
  const auto dir = temp_dir("store");
  std::string cam_id;
  {
    SqliteStore s(dir);
    EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
    CamRecord c{new_ulid(), now_rfc3339(), json{{"cam", json::object()}}, json{{"passed", true}}, std::string(84, '\0'),
                "0\nSECTION", "<svg/>", "<svg/>"};
    s.put_cam(c);
    cam_id = c.id;
    EXPECT_THROW(s.put_cam(c), StoreError);  // same id: the whole insert is rolled back
    JobRecord j{new_ulid(), "sweep", "running", 0.5, now_rfc3339(), now_rfc3339(), json::object(), nullptr, nullptr};
    s.put_job(j);
    EXPECT_EQ(s.job(j.id)->state, "running");
  }
  SqliteStore again(dir);  // a restart
  EXPECT_EQ(again.interrupted_jobs(), 1);
  EXPECT_EQ(again.cam_count(), 1);
  EXPECT_EQ(again.cam_file(cam_id, CamFile::kStl)->size(), 84u);
  EXPECT_EQ(*again.cam_file(cam_id, CamFile::kDxf), "0\nSECTION");
  auto list = again.list_cams(10, std::nullopt);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_TRUE(again.list_cams(10, list[0].id).empty());
  const auto counts = again.job_counts();
  for (const auto& [state, n] : counts) EXPECT_EQ(n, state == "failed" ? 1 : 0) << state;

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "cyclo.db").string().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
  std::filesystem::remove_all(dir);
}

// Turns the SQLite store in `dir` back into what a binary of schema `version` wrote: each migration above it
// undone, newest first (one entry per migration, so a new one is one line here, not an edit of every test).
void roll_back_to(const std::filesystem::path& dir, int version) {
  static const std::map<int, const char*> undo = {
      {11, "ALTER TABLE campaigns DROP COLUMN mass_moment;"},
      {10, "DROP TABLE job_chunks; ALTER TABLE jobs DROP COLUMN chunk_count; ALTER TABLE jobs DROP COLUMN owner; "
           "ALTER TABLE jobs DROP COLUMN replicas;"},
      {9, "ALTER TABLE cams DROP COLUMN notes; ALTER TABLE cams DROP COLUMN label;"},
      {8, "DROP TABLE aerofoils;"},
      {7, "ALTER TABLE cams DROP COLUMN threemf;"},
      {6, "ALTER TABLE campaigns DROP COLUMN controller;"},
      {5, "DROP TABLE campaign_cams;"},
      {4, "DROP INDEX runs_by_cam; ALTER TABLE runs DROP COLUMN model;"},
      {3, "DROP TABLE calibrations; ALTER TABLE campaigns DROP COLUMN calibration;"},
  };
  ASSERT_EQ(undo.rbegin()->first, Store::kSchemaVersion) << "a new migration needs its undo step here";
  std::string sql;
  for (int v = Store::kSchemaVersion; v > version; --v) sql += std::string(undo.at(v)) + " ";
  sql += "UPDATE schema_version SET version = " + std::to_string(version) + ";";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "cyclo.db").string().c_str(), &db), SQLITE_OK);
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  const std::string why = sqlite3_errmsg(db);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << why;
}

// A database written by a version-1 binary (cams and jobs only) opens, migrates to campaigns and runs,
// and keeps its cams.
TEST(Store, MigratesAVersion1DatabaseToCampaigns) {
  const auto dir = temp_dir("store-v1");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "cyclo.db").string().c_str(), &db), SQLITE_OK);
    const char* v1 = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version (version) VALUES (1);
CREATE TABLE cams (id TEXT PRIMARY KEY, created_at TEXT NOT NULL, request TEXT NOT NULL, manifest TEXT NOT NULL,
  stl BLOB NOT NULL, dxf BLOB NOT NULL, svg BLOB NOT NULL, departure_svg BLOB NOT NULL);
CREATE TABLE jobs (id TEXT PRIMARY KEY, kind TEXT NOT NULL,
  state TEXT NOT NULL CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  progress REAL NOT NULL DEFAULT 0, created_at TEXT NOT NULL, updated_at TEXT NOT NULL, request TEXT NOT NULL,
  result TEXT, error TEXT);
CREATE INDEX jobs_by_state ON jobs (state);
INSERT INTO cams VALUES ('01M9S5EW45V5B7M7RQ88JDR50T', '2026-12-01T00:00:00.000Z', '{}', '{"passed":true}',
  'stl', 'dxf', '<svg/>', '<svg/>');
)sql";
    ASSERT_EQ(sqlite3_exec(db, v1, nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  SqliteStore s(dir);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  EXPECT_EQ(s.cam_count(), 1);
  EXPECT_EQ(*s.cam_file("01M9S5EW45V5B7M7RQ88JDR50T", CamFile::kStl), "stl");

  CampaignRecord c{new_ulid(), now_rfc3339(), "rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
  s.put_campaign(c);
  RunRecord r{new_ulid(), c.id, now_rfc3339(), "baseline", json::array(), std::nullopt,
              json{{"z", {0.1, 0.2}}}, json{{"revolutions", 8}}, true};
  s.put_run(r);
  RunRecord orphan = r;
  orphan.id = new_ulid();
  orphan.campaign_id = new_ulid();
  EXPECT_THROW(s.put_run(orphan), StoreError);  // no such campaign: nothing written
  RunRecord bad = r;
  bad.id = new_ulid();
  bad.kind = "guess";
  EXPECT_THROW(s.put_run(bad), StoreError);
  EXPECT_EQ(s.campaign(c.id)->run_count, 1);
  const auto runs = s.runs(c.id, true);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].reduction["revolutions"], 8);
  EXPECT_TRUE(s.runs(c.id)[0].reduced);
  EXPECT_EQ(s.list_campaigns(10, std::nullopt).size(), 1u);

  // Several cams are one transaction: a duplicate id among them stores none.
  CamRecord a{new_ulid(), now_rfc3339(), json::object(), json::object(), "a", "a", "a", "a"};
  CamRecord b = a;
  EXPECT_THROW(s.put_cams({a, b}), StoreError);
  EXPECT_EQ(s.cam_count(), 1);
  b.id = new_ulid();
  s.put_cams({a, b});
  EXPECT_EQ(s.cam_count(), 3);
  std::filesystem::remove_all(dir);
}

// Version 5: the cams ordered from a campaign are listed with it, in order, and stay listed (as deleted)
// when a cam is deleted; a set is stored whole or not at all.
TEST(Store, CampaignCamsKeepTheirOrderAndOutliveTheirCams) {
  const auto dir = temp_dir("store-campaign-cams");
  SqliteStore s(dir);
  CampaignRecord c{new_ulid(), now_rfc3339(), "rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
  s.put_campaign(c);
  CamRecord a{new_ulid(), now_rfc3339(), json::object(), json::object(), "a", "a", "a", "a"};
  CamRecord b{new_ulid(), now_rfc3339(), json::object(), json::object(), "b", "b", "b", "b"};
  s.put_campaign_cams(c.id, {a, b},
                      {{0, a.id, "perturbation", json{{"component", "sine"}}, a.created_at, true},
                       {0, b.id, "perturbation", json{{"component", "cosine"}}, b.created_at, true}});
  CamRecord d{new_ulid(), now_rfc3339(), json::object(), json::object(), "d", "d", "d", "d"};
  s.put_campaign_cams(c.id, {d}, {{0, d.id, "single_step", json{{"hhc", json::array()}}, d.created_at, true}});
  // A bad kind stores neither the cam nor its entry.
  CamRecord e{new_ulid(), now_rfc3339(), json::object(), json::object(), "e", "e", "e", "e"};
  EXPECT_THROW(s.put_campaign_cams(c.id, {e}, {{0, e.id, "guess", json::object(), e.created_at, true}}), StoreError);
  EXPECT_FALSE(s.cam(e.id));
  EXPECT_EQ(s.delete_cam(b.id), CamDeletion::kDeleted);
  const auto cams = s.campaign_cams(c.id);
  ASSERT_EQ(cams.size(), 3u);
  EXPECT_EQ(cams[0].cam_id, a.id);
  EXPECT_EQ(cams[1].cam_id, b.id);
  EXPECT_EQ(cams[2].cam_id, d.id);
  EXPECT_EQ(cams[2].position, 2);
  EXPECT_EQ(cams[1].detail["component"], "cosine");
  EXPECT_TRUE(cams[0].stored);
  EXPECT_FALSE(cams[1].stored);
  EXPECT_EQ(cams[2].kind, "single_step");
  std::filesystem::remove_all(dir);
}

// Version 3: a version-2 database keeps its campaigns; calibrations are unique by name and a campaign's
// default calibration must be a stored one.
TEST(Store, MigratesAVersion2DatabaseToCalibrations) {
  const auto dir = temp_dir("store-v2");
  const std::string campaign_id = new_ulid();
  {
    SqliteStore s(dir);  // today's binary, then the database is put back to version 2 as a v2 binary left it
    CampaignRecord c{campaign_id, now_rfc3339(), "old rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
    s.put_campaign(c);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 2));
  SqliteStore s(dir);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  ASSERT_TRUE(s.campaign(campaign_id));
  EXPECT_EQ(s.campaign(campaign_id)->name, "old rig");
  EXPECT_FALSE(s.campaign(campaign_id)->calibration);

  const json axes = {{"fx", {{"source", "table"}, {"points", json::array()}}}};
  CalibrationRecord cal{new_ulid(), "rig-a", now_rfc3339(), "balance as mounted", json{{"fx", "as posted"}}, axes};
  s.put_calibration(cal);
  CalibrationRecord again = cal;
  again.id = new_ulid();
  EXPECT_THROW(s.put_calibration(again), StoreConflict);  // the name is taken: nothing written
  EXPECT_EQ(s.list_calibrations(10, std::nullopt).size(), 1u);
  EXPECT_EQ(s.calibration("rig-a")->axes, axes);
  EXPECT_TRUE(s.calibration("rig-a")->request.is_null());  // only when asked for
  EXPECT_EQ(s.calibration("rig-a", true)->request, cal.request);
  EXPECT_FALSE(s.calibration("rig-b"));

  CampaignRecord with{new_ulid(), now_rfc3339(), "new rig", json::object(), json::array({3}), 0, std::string("rig-a")};
  s.put_campaign(with);
  EXPECT_EQ(*s.campaign(with.id)->calibration, "rig-a");
  CampaignRecord dangling = with;
  dangling.id = new_ulid();
  dangling.calibration = "nowhere";
  EXPECT_THROW(s.put_campaign(dangling), StoreError);  // foreign key: no such calibration
  EXPECT_FALSE(s.campaign(dangling.id));
  std::filesystem::remove_all(dir);
}

// Version 4: a run carries the model's prediction; a version-3 database's runs come back without one, for
// the service to compute once (runs_without_model / set_run_model).
TEST(Store, MigratesAVersion3DatabaseToStoredPredictions) {
  const auto dir = temp_dir("store-v3");
  CampaignRecord c{new_ulid(), now_rfc3339(), "rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
  RunRecord old_run{new_ulid(), c.id, now_rfc3339(), "baseline", json::array(), std::nullopt, json{{"z", {0.1}}}, nullptr, false};
  {
    SqliteStore s(dir);
    s.put_campaign(c);
    s.put_run(old_run);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 3));
  SqliteStore s(dir);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  const auto missing = s.runs_without_model();
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0].id, old_run.id);
  EXPECT_EQ(missing[0].campaign_id, c.id);
  EXPECT_TRUE(s.runs(c.id)[0].model.is_null());
  const json model = {{"labels", {"ctx_s_4"}}, {"z", {0.25}}, {"j", 0.0625}, {"v", 0.25}};
  s.set_run_model(old_run.id, model);
  EXPECT_TRUE(s.runs_without_model().empty());
  EXPECT_EQ(s.runs(c.id)[0].model, model);

  RunRecord with = old_run;
  with.id = new_ulid();
  with.model = model;
  s.put_run(with);
  EXPECT_EQ(s.runs(c.id, true)[1].model, model);
  EXPECT_TRUE(s.runs_without_model().empty());
  std::filesystem::remove_all(dir);
}

// Version 6: a campaign's controller settings. A version-5 database's campaigns come back with none (the batch
// identification, the default); setting and clearing one survives a reopen; an unknown campaign is not found.
TEST(Store, MigratesAVersion5DatabaseToCampaignControllers) {
  const auto dir = temp_dir("store-v5");
  CampaignRecord c{new_ulid(), now_rfc3339(), "rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
  {
    SqliteStore s(dir);
    s.put_campaign(c);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 5));
  const json settings = {{"identification", "kalman"}, {"measurement_sd", 1e-4}};
  {
    SqliteStore s(dir);
    EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
    ASSERT_TRUE(s.campaign(c.id));
    EXPECT_TRUE(s.campaign(c.id)->controller.is_null());
    EXPECT_TRUE(s.set_campaign_controller(c.id, settings));
    EXPECT_FALSE(s.set_campaign_controller(new_ulid(), settings));
  }
  {
    SqliteStore s(dir);
    EXPECT_EQ(s.campaign(c.id)->controller, settings);
    EXPECT_TRUE(s.set_campaign_controller(c.id, nullptr));
    EXPECT_TRUE(s.campaign(c.id)->controller.is_null());
  }
  std::filesystem::remove_all(dir);
}

// Version 11: a campaign's identified mass moment. A version-10 database's campaigns come back with none
// (never identified); setting and clearing one survives a reopen; an unknown campaign is not found; the
// controller settings stored beside it are untouched.
TEST(Store, MigratesAVersion10DatabaseToStoredMassMoments) {
  const auto dir = temp_dir("store-v10");
  CampaignRecord c{new_ulid(), now_rfc3339(), "rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
  const json settings = {{"identification", "rls"}};
  {
    SqliteStore s(dir);
    s.put_campaign(c);
    ASSERT_TRUE(s.set_campaign_controller(c.id, settings));
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 10));
  const json mm = {{"status", "identified"}, {"estimate_kg_m", 0.0123}, {"sd_kg_m", 0.0004},
                   {"runs", json::array({new_ulid(), new_ulid()})}, {"identified_at", now_rfc3339()}};
  {
    SqliteStore s(dir);
    EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
    ASSERT_TRUE(s.campaign(c.id));
    EXPECT_TRUE(s.campaign(c.id)->mass_moment.is_null());
    EXPECT_TRUE(s.set_campaign_mass_moment(c.id, mm));
    EXPECT_FALSE(s.set_campaign_mass_moment(new_ulid(), mm));
  }
  {
    SqliteStore s(dir);
    EXPECT_EQ(s.campaign(c.id)->mass_moment, mm);
    EXPECT_EQ(s.campaign(c.id)->controller, settings);
    EXPECT_EQ(s.list_campaigns(10, std::nullopt).at(0).mass_moment, mm);
    EXPECT_TRUE(s.set_campaign_mass_moment(c.id, nullptr));
    EXPECT_TRUE(s.campaign(c.id)->mass_moment.is_null());
  }
  std::filesystem::remove_all(dir);
}

// Version 7: a cam keeps its 3MF package; a version-6 database's cams come back without one (and still with
// their STL), a draft without a mesh stores none, and the 3MF counts against the quota.
TEST(Store, MigratesAVersion6DatabaseToStored3mf) {
  const auto dir = temp_dir("store-v6");
  CamRecord old_cam{new_ulid(), now_rfc3339(), json::object(), json{{"passed", true}}, "stl", "dxf", "<svg/>", "<svg/>"};
  CampaignRecord c{new_ulid(), now_rfc3339(), "rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
  {
    SqliteStore s(dir);
    s.put_cam(old_cam);
    s.put_campaign(c);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 6));
  SqliteStore s(dir);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  EXPECT_EQ(*s.cam_file(old_cam.id, CamFile::kStl), "stl");
  EXPECT_FALSE(s.cam_file(old_cam.id, CamFile::kThreeMf));
  EXPECT_FALSE(s.cam(old_cam.id)->has_threemf);

  CamRecord with = old_cam;
  with.id = new_ulid();
  with.threemf = std::string("PK\x03\x04", 4) + std::string(100, 'z');
  CamRecord draft = old_cam;
  draft.id = new_ulid();  // a draft whose outlines cross: no mesh, no 3MF
  s.put_campaign_cams(c.id, {with, draft},
                      {{0, with.id, "perturbation", json::object(), with.created_at, true},
                       {0, draft.id, "perturbation", json::object(), draft.created_at, true}});
  EXPECT_EQ(*s.cam_file(with.id, CamFile::kThreeMf), with.threemf);
  EXPECT_TRUE(s.cam(with.id)->has_threemf);
  EXPECT_FALSE(s.cam_file(draft.id, CamFile::kThreeMf));
  EXPECT_FALSE(s.cam(draft.id)->has_threemf);
  const auto listed = s.list_cams(10, std::nullopt);
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[0].has_threemf, listed[0].id == with.id);
  EXPECT_EQ(listed[1].has_threemf, listed[1].id == with.id);
  const auto cams = s.campaign_cams(c.id);
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_TRUE(cams[0].has_threemf);
  EXPECT_FALSE(cams[1].has_threemf);

  // The quota counts the 3MF: a cam whose other files fit but whose 3MF does not is refused whole.
  s.set_quota(s.used_bytes() + (300u << 10));
  CamRecord big = old_cam;
  big.id = new_ulid();
  big.threemf = std::string(400u << 10, 'm');
  EXPECT_THROW(s.put_cam(big), StoreFull);
  EXPECT_FALSE(s.cam(big.id));
  big.threemf = std::string(100u << 10, 'm');
  s.put_cam(big);
  EXPECT_EQ(s.cam_file(big.id, CamFile::kThreeMf)->size(), 100u << 10);
  std::filesystem::remove_all(dir);
}

// Version 8: stored aerofoils, unique by name (a taken name stores nothing), found by name with their tables,
// listed newest first without them; a version-7 database gains the table and keeps its cams.
TEST(Store, StoredAerofoilsAreUniqueByName) {
  const auto dir = temp_dir("store-aerofoils");
  CamRecord cam{new_ulid(), now_rfc3339(), json::object(), json{{"passed", true}}, "stl", "dxf", "<svg/>", "<svg/>", "3mf"};
  {
    SqliteStore s(dir);
    s.put_cam(cam);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 7));
  SqliteStore s(dir);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  EXPECT_EQ(*s.cam_file(cam.id, CamFile::kThreeMf), "3mf");
  const json summary = {{"tables", json::array({json{{"reynolds", 40000}}})}};
  AerofoilRecord a{new_ulid(), "n18", now_rfc3339(), "tunnel", json{{"format", "csv"}}, "! AeroDyn text\n", summary};
  s.put_aerofoil(a);
  AerofoilRecord again = a;
  again.id = new_ulid();
  again.aerodyn = "other";
  EXPECT_THROW(s.put_aerofoil(again), StoreConflict);
  EXPECT_EQ(s.aerofoil("n18")->aerodyn, a.aerodyn);  // the first one, unchanged
  EXPECT_TRUE(s.aerofoil("n18")->request.is_null());
  EXPECT_EQ(s.aerofoil("n18", true)->request, a.request);
  EXPECT_EQ(s.aerofoil("n18")->summary, summary);
  EXPECT_FALSE(s.aerofoil("n19"));
  AerofoilRecord b{new_ulid(), "plate", now_rfc3339(), "", json::object(), "text", summary};
  s.put_aerofoil(b);
  const auto list = s.list_aerofoils(10, std::nullopt);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].name, "plate");
  EXPECT_EQ(list[1].name, "n18");
  EXPECT_TRUE(list[1].aerodyn.empty());  // the listing carries no tables
  EXPECT_EQ(s.list_aerofoils(10, list[0].id).size(), 1u);
  std::filesystem::remove_all(dir);
}

// Version 9: a cam's label and notes. A version-8 database's cams come back with none and unchanged otherwise; a
// label is set, edited and cleared without touching the cam's request, manifest or files.
// A version-9 database (before job chunks) migrates to 10: its jobs keep their states and results, count one
// chunk each, and the chunk table is there, empty.
TEST(Store, MigratesAVersion9DatabaseToJobChunks) {
  const auto dir = temp_dir("store-v9");
  JobRecord job{new_ulid(), "sweep", "queued", 0, now_rfc3339(), now_rfc3339(), json{{"sweep", json::object()}}};
  {
    SqliteStore s(dir);
    s.put_job(job);
    s.update_job(job.id, "succeeded", 1.0, json{{"status", "completed"}}, nullptr);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 9));
  {
    SqliteStore s(dir);
    EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
    const auto j = s.job(job.id);
    ASSERT_TRUE(j);
    EXPECT_EQ(j->state, "succeeded");
    EXPECT_EQ(j->result, (json{{"status", "completed"}}));
    EXPECT_TRUE(j->replicas.is_null());
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "cyclo.db").string().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT chunk_count, (SELECT count(*) FROM job_chunks) FROM jobs", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 1);
  EXPECT_EQ(sqlite3_column_int(st, 1), 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  std::filesystem::remove_all(dir);
}

TEST(Store, MigratesAVersion8DatabaseToCamLabels) {
  const auto dir = temp_dir("store-v8");
  CamRecord old_cam{new_ulid(), now_rfc3339(), json{{"hhc", json::array()}}, json{{"passed", true}}, "stl", "dxf",
                    "<svg/>", "<svg/>", "3mf"};
  {
    SqliteStore s(dir);
    s.put_cam(old_cam);
  }
  ASSERT_NO_FATAL_FAILURE(roll_back_to(dir, 8));
  SqliteStore s(dir);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  ASSERT_TRUE(s.cam(old_cam.id));
  EXPECT_EQ(s.cam(old_cam.id)->label, "");
  EXPECT_EQ(s.cam(old_cam.id)->notes, "");
  EXPECT_EQ(s.cam(old_cam.id)->manifest, old_cam.manifest);
  EXPECT_EQ(*s.cam_file(old_cam.id, CamFile::kThreeMf), "3mf");

  CamRecord labelled = old_cam;
  labelled.id = new_ulid();
  labelled.label = "3/Rev 2.15 \u00b0 at 9.1 \u00b0, rig A";
  labelled.notes = "printed 2 Dec\n\tshimmed 0.1 mm";
  s.put_cam(labelled);
  EXPECT_EQ(s.cam(labelled.id)->label, labelled.label);
  EXPECT_EQ(s.cam(labelled.id)->notes, labelled.notes);
  const auto listed = s.list_cams(10, std::nullopt);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].label, labelled.label);  // newest first
  EXPECT_EQ(listed[1].label, "");

  // Notes only: the label stays; "" clears; an unknown cam is false and changes nothing.
  EXPECT_TRUE(s.set_cam_label(labelled.id, std::nullopt, std::string("reprinted")));
  EXPECT_EQ(s.cam(labelled.id)->label, labelled.label);
  EXPECT_EQ(s.cam(labelled.id)->notes, "reprinted");
  EXPECT_TRUE(s.set_cam_label(old_cam.id, std::string("baseline"), std::nullopt));
  EXPECT_EQ(s.cam(old_cam.id)->label, "baseline");
  EXPECT_TRUE(s.set_cam_label(labelled.id, std::string(""), std::string("")));
  EXPECT_EQ(s.cam(labelled.id)->label, "");
  EXPECT_EQ(s.cam(labelled.id)->notes, "");
  EXPECT_FALSE(s.set_cam_label("01ARZ3NDEKTSV4RRFFQ69G5FAV", std::string("x"), std::nullopt));
  EXPECT_EQ(s.cam(old_cam.id)->manifest, old_cam.manifest);
  EXPECT_EQ(*s.cam_file(old_cam.id, CamFile::kStl), "stl");
  std::filesystem::remove_all(dir);
}

// The quota counts the database's pages in use: a write past it throws StoreFull and changes nothing; a
// deleted cam's pages are used again. A cam a run names cannot be deleted.
TEST(Store, QuotaAndDeletingCams) {
  const auto dir = temp_dir("store-quota");
  SqliteStore s(dir);
  const std::size_t empty = s.used_bytes();
  EXPECT_GT(empty, 0u);
  s.set_quota(empty + (600u << 10));
  const auto cam = [] {
    return CamRecord{new_ulid(), now_rfc3339(), json::object(), json{{"passed", true}}, std::string(200u << 10, 's'),
                     "dxf", "<svg/>", "<svg/>"};
  };
  const CamRecord a = cam(), b = cam();
  s.put_cam(a);
  s.put_cam(b);
  const CamRecord c = cam();
  EXPECT_THROW(s.put_cam(c), StoreFull);  // 3 x 200 KiB and the schema do not fit in 600 KiB
  EXPECT_EQ(s.cam_count(), 2);
  EXPECT_FALSE(s.cam(c.id));
  EXPECT_THROW(s.put_cams({cam()}), StoreFull);

  EXPECT_EQ(s.delete_cam(a.id), CamDeletion::kDeleted);
  EXPECT_EQ(s.delete_cam(a.id), CamDeletion::kNotFound);
  EXPECT_FALSE(s.cam_file(a.id, CamFile::kStl));
  EXPECT_NO_THROW(s.put_cam(c));  // the freed pages hold it
  EXPECT_EQ(s.cam_count(), 2);

  s.set_quota(0);
  CampaignRecord campaign{new_ulid(), now_rfc3339(), "rig", json::object(), json::array({3}), 0};
  s.put_campaign(campaign);
  RunRecord run{new_ulid(), campaign.id, now_rfc3339(), "baseline", json::array(), b.id, json{{"z", {0.1}}}, nullptr, false};
  s.put_run(run);
  std::string user;
  EXPECT_EQ(s.delete_cam(b.id, &user), CamDeletion::kInUse);
  EXPECT_EQ(user, campaign.id + "/" + run.id);
  EXPECT_TRUE(s.cam(b.id));
  ASSERT_TRUE(s.delete_run(campaign.id, run.id));
  EXPECT_EQ(s.delete_cam(b.id), CamDeletion::kDeleted);

  // A new job counts; its bookkeeping does not, so a job can always be recorded as failed.
  JobRecord j{new_ulid(), "sweep", "running", 0.5, now_rfc3339(), now_rfc3339(), json::object(), nullptr, nullptr};
  s.put_job(j);
  s.set_quota(1);
  JobRecord k = j;
  k.id = new_ulid();
  EXPECT_THROW(s.put_job(k), StoreFull);
  EXPECT_THROW(s.update_job(j.id, "succeeded", 1.0, json{{"grid", "big"}}, nullptr), StoreFull);
  EXPECT_NO_THROW(s.update_job(j.id, "failed", 1.0, nullptr, json{{"code", "store_full"}}));
  EXPECT_EQ(s.job(j.id)->state, "failed");
  std::filesystem::remove_all(dir);
}


// GET /v1/cams/{id}/loads.svg draws the plot from the stored manifest's loads; a cam stored before manifests
// carried them (one written here straight into the store) answers 404 saying so, and an unknown cam 404 "no cam".
TEST(CamLoadsRoute, ACamStoredWithoutLoadsAnswers404WithTheReason) {
  const auto dir = temp_dir("loads-route");
  const std::string id = new_ulid();
  {
    SqliteStore s(dir);
    s.put_cam({id, now_rfc3339(), json{{"cam", json::object()}}, json{{"passed", true}, {"format", "cyclo-cam"}},
               std::string(84, '\0'), "0\nSECTION", "<svg/>", "<svg/>"});
  }
  Config config;
  config.data_dir = dir.string();
  config.port = 0;
  config.threads = 1;
  Service service(config);
  const int port = service.bind();
  std::thread server([&] { service.serve(); });
  const std::string old_cam = http_get(port, "/v1/cams/" + id + "/loads.svg");
  const std::string ghost = http_get(port, "/v1/cams/" + new_ulid() + "/loads.svg");
  const std::string doc = http_get(port, "/v1/cams/" + id);
  service.stop();
  server.join();
  EXPECT_EQ(old_cam.rfind("HTTP/1.1 404", 0), 0u) << old_cam;
  EXPECT_NE(old_cam.find("has no pin and groove loads in its manifest"), std::string::npos) << old_cam;
  EXPECT_NE(old_cam.find("order it again"), std::string::npos) << old_cam;
  EXPECT_EQ(ghost.rfind("HTTP/1.1 404", 0), 0u) << ghost;
  EXPECT_NE(ghost.find("no cam"), std::string::npos) << ghost;
  // Its document links no loads plot.
  EXPECT_EQ(doc.rfind("HTTP/1.1 200", 0), 0u) << doc;
  EXPECT_EQ(doc.find("loads.svg"), std::string::npos) << doc;
}

}  // namespace
}  // namespace cyclo::service
