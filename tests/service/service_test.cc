// Unit tests of the service's pieces that need no socket: flags and environment, ids, tokens, store.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "cyclo/service/auth.h"
#include "cyclo/service/config.h"
#include "cyclo/service/ids.h"
#include "cyclo/service/problem.h"
#include "cyclo/service/store.h"

namespace cyclo::service {
namespace {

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
                        "--tokens-file", "--open-reads", "CYCLO_BIND", "CYCLO_TOKENS_FILE", "CYCLO_OPEN_READS"})
    EXPECT_NE(help.find(f), std::string::npos) << f;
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
}

TEST(Store, MigratesCamsAtomicallyAndMarksInterruptedJobs) {
  const auto dir = temp_dir("store");
  std::string cam_id;
  {
    Store s(dir);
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
  Store again(dir);  // a restart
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
  Store s(dir);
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

// Version 3: a version-2 database keeps its campaigns; calibrations are unique by name and a campaign's
// default calibration must be a stored one.
TEST(Store, MigratesAVersion2DatabaseToCalibrations) {
  const auto dir = temp_dir("store-v2");
  const std::string campaign_id = new_ulid();
  {
    Store s(dir);  // today's binary, then the database is put back to version 2 as a v2 binary left it
    CampaignRecord c{campaign_id, now_rfc3339(), "old rig", json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
    s.put_campaign(c);
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "cyclo.db").string().c_str(), &db), SQLITE_OK);
    const char* down = "DROP TABLE calibrations; ALTER TABLE campaigns DROP COLUMN calibration; UPDATE schema_version SET version = 2;";
    ASSERT_EQ(sqlite3_exec(db, down, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  Store s(dir);
  EXPECT_EQ(s.schema_version(), 3);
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

}  // namespace
}  // namespace cyclo::service
