// The store's contract, the same tests for both backends (SQLite and PostgreSQL, the latter on the tests'
// cluster, one fresh database per test): what a caller of Store may rely on whichever --database names.
// Backend-specific behaviour (SQLite's own migrations from old files, PostgreSQL's migration lock and
// reconnection) is tested at the end, per backend.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <random>
#include <set>
#include <thread>

#include "../pg/test_cluster.h"
#include "cyclo/service/ids.h"
#include "cyclo/service/pg.h"
#include "cyclo/service/pg_store.h"
#include "cyclo/service/sqlite_store.h"
#include "cyclo/service/server.h"
#include "cyclo/service/store.h"
#include "http_get.h"

namespace cyclo::service {
namespace {

enum class Backend { kSqlite, kPostgres };
void PrintTo(Backend b, std::ostream* os) { *os << (b == Backend::kSqlite ? "sqlite" : "postgresql"); }

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(gen() & 0xff);
  return s;
}

/// Every byte value, NUL first, then random bytes: what a binary STL or a 3MF (a zip) may hold.
std::string binary_file(std::size_t n, unsigned seed) {
  std::string s;
  for (int k = 0; k < 256; ++k) s.push_back(static_cast<char>(k));
  return s + random_bytes(n, seed);
}

CamRecord make_cam(std::size_t stl_bytes = 84, unsigned seed = 1) {
  return CamRecord{new_ulid(), now_rfc3339(), json{{"cam", {{"rpm", 600}}}}, json{{"passed", true}},
                   binary_file(stl_bytes, seed), "0\nSECTION\n", "<svg/>", "<svg id=\"d\"/>"};
}

CampaignRecord make_campaign(const std::string& name = "rig") {
  return CampaignRecord{new_ulid(), now_rfc3339(), name, json{{"operating_point", {{"rpm", 600}}}}, json::array({3}), 0};
}

RunRecord make_run(const std::string& campaign_id, std::optional<std::string> cam_id = std::nullopt) {
  return RunRecord{new_ulid(), campaign_id, now_rfc3339(), "baseline", json::array(), std::move(cam_id),
                   json{{"z", {0.1, 0.2}}}, nullptr, false};
}

class StoreContract : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::kSqlite) {
      dir_ = std::filesystem::temp_directory_path() / ("cyclo-store-contract-" + new_ulid());
      database_ = "sqlite:" + (dir_ / "cyclo.db").string();
    } else {
      database_ = test::pg::fresh_database("store");
    }
    store_ = open();
  }
  void TearDown() override {
    store_.reset();
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  /// Another store on the same database: a restart, or (PostgreSQL) a second replica.
  std::unique_ptr<Store> open() { return open_store(database_, dir_); }
  bool postgres() const { return GetParam() == Backend::kPostgres; }

  std::filesystem::path dir_;
  std::string database_;
  std::unique_ptr<Store> store_;
};

TEST_P(StoreContract, OpensAtTheCurrentSchemaAndNamesItsBackend) {
  Store& s = *store_;
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  EXPECT_EQ(s.backend(), postgres() ? "postgresql" : "sqlite");
  EXPECT_EQ(s.cam_count(), 0);
  auto again = open();  // a second open of a migrated store changes nothing
  EXPECT_EQ(again->schema_version(), Store::kSchemaVersion);
}

TEST_P(StoreContract, CamFilesRoundTripByteForByte) {
  Store& s = *store_;
  CamRecord c = make_cam(1 << 20, 7);  // a 1 MiB binary STL
  c.threemf = std::string("PK\x03\x04", 4) + binary_file(600u << 10, 8);
  c.dxf = "0\nSECTION\n2\nENTITIES\n" + std::string(1000, 'x') + "\n0\nEOF\n";
  c.svg = "<svg xmlns=\"http://www.w3.org/2000/svg\">\xE2\x80\x94 \xC2\xB0</svg>";
  c.label = "3/Rev 2.15 \u00b0";
  c.notes = "printed\n\tshimmed 0.1 mm";
  s.put_cam(c);
  CamRecord draft = make_cam(84, 9);  // no mesh: no 3MF
  s.put_cam(draft);

  auto again = open();  // read back through another connection (a restart, or the other replica)
  for (Store* st : {&s, again.get()}) {
    EXPECT_TRUE(*st->cam_file(c.id, CamFile::kStl) == c.stl) << "the STL's bytes differ";
    EXPECT_TRUE(*st->cam_file(c.id, CamFile::kThreeMf) == c.threemf) << "the 3MF's bytes differ";
    EXPECT_EQ(*st->cam_file(c.id, CamFile::kDxf), c.dxf);
    EXPECT_EQ(*st->cam_file(c.id, CamFile::kSvg), c.svg);
    EXPECT_EQ(*st->cam_file(c.id, CamFile::kDepartureSvg), c.departure_svg);
    const auto summary = st->cam(c.id);
    ASSERT_TRUE(summary);
    EXPECT_EQ(summary->created_at, c.created_at);
    EXPECT_EQ(summary->manifest, c.manifest);
    EXPECT_TRUE(summary->has_threemf);
    EXPECT_EQ(summary->label, c.label);
    EXPECT_EQ(summary->notes, c.notes);
    EXPECT_FALSE(st->cam_file(draft.id, CamFile::kThreeMf));
    EXPECT_FALSE(st->cam(draft.id)->has_threemf);
    EXPECT_EQ(*st->cam_file(draft.id, CamFile::kStl), draft.stl);
    EXPECT_FALSE(st->cam_file(new_ulid(), CamFile::kStl));
    EXPECT_FALSE(st->cam(new_ulid()));
  }
  // Same id again: refused, nothing changed.
  CamRecord dup = c;
  dup.stl = "other";
  EXPECT_THROW(s.put_cam(dup), StoreError);
  EXPECT_TRUE(*s.cam_file(c.id, CamFile::kStl) == c.stl);
  EXPECT_EQ(s.cam_count(), 2);
}

TEST_P(StoreContract, ListingsAreNewestFirstAndPageWithoutGapsOrRepeats) {
  Store& s = *store_;
  std::vector<std::string> cams, campaigns, calibrations, aerofoils;
  for (int i = 0; i < 23; ++i) {
    const std::string n = std::to_string(i);  // (GCC 12 warns, wrongly, on "literal" + std::to_string(i) here)
    CamRecord c = make_cam(84, i);
    s.put_cam(c);
    cams.push_back(c.id);
    CampaignRecord k = make_campaign(std::string("c").append(n));
    s.put_campaign(k);
    campaigns.push_back(k.id);
    CalibrationRecord cal{new_ulid(), std::string("cal-").append(n), now_rfc3339(), "", json::object(), json{{"fx", i}}};
    s.put_calibration(cal);
    calibrations.push_back(cal.id);
    AerofoilRecord a{new_ulid(), std::string("foil-").append(n), now_rfc3339(), "", json::object(), "text", json{{"n", i}}};
    s.put_aerofoil(a);
    aerofoils.push_back(a.id);
  }
  const auto pages = [](auto list, std::vector<std::string> ids) {
    std::reverse(ids.begin(), ids.end());  // newest first
    std::vector<std::string> seen;
    std::optional<std::string> before;
    std::vector<std::size_t> sizes;
    for (;;) {
      const auto page = list(10, before);
      sizes.push_back(page.size());
      if (page.empty()) break;
      for (const auto& item : page) seen.push_back(item.id);
      before = page.back().id;
    }
    EXPECT_EQ(seen, ids);
    EXPECT_EQ(sizes, (std::vector<std::size_t>{10, 10, 3, 0}));
  };
  pages([&](int n, const auto& b) { return s.list_cams(n, b); }, cams);
  pages([&](int n, const auto& b) { return s.list_campaigns(n, b); }, campaigns);
  pages([&](int n, const auto& b) { return s.list_calibrations(n, b); }, calibrations);
  pages([&](int n, const auto& b) { return s.list_aerofoils(n, b); }, aerofoils);
  EXPECT_EQ(s.list_cams(5, std::nullopt)[0].id, cams.back());
  EXPECT_EQ(s.list_calibrations(1, std::nullopt)[0].name, "cal-22");
  EXPECT_TRUE(s.list_aerofoils(1, std::nullopt)[0].aerodyn.empty());  // the listing carries no tables
  EXPECT_EQ(s.cam_count(), 23);
}

TEST_P(StoreContract, ACamARunNamesIsNotDeleted) {
  Store& s = *store_;
  const CamRecord cam = make_cam();
  s.put_cam(cam);
  const CampaignRecord campaign = make_campaign();
  s.put_campaign(campaign);
  const RunRecord run = make_run(campaign.id, cam.id);
  s.put_run(run);
  std::string user;
  EXPECT_EQ(s.delete_cam(cam.id, &user), CamDeletion::kInUse);
  EXPECT_EQ(user, campaign.id + "/" + run.id);
  EXPECT_TRUE(s.cam(cam.id));
  EXPECT_FALSE(s.delete_run(campaign.id, new_ulid()));
  EXPECT_FALSE(s.delete_run(new_ulid(), run.id));
  ASSERT_TRUE(s.delete_run(campaign.id, run.id));
  EXPECT_EQ(s.delete_cam(cam.id), CamDeletion::kDeleted);
  EXPECT_EQ(s.delete_cam(cam.id), CamDeletion::kNotFound);
  EXPECT_FALSE(s.cam_file(cam.id, CamFile::kStl));
  EXPECT_EQ(s.cam_count(), 0);
}

TEST_P(StoreContract, QuotaRefusesWholeWritesAndDeletingMakesRoom) {
  Store& s = *store_;
  const std::size_t empty = s.used_bytes();
  s.set_quota(empty + (600u << 10));
  const auto cam = [] {
    CamRecord c = make_cam();
    c.stl = std::string(200u << 10, 's');
    return c;
  };
  const CamRecord a = cam(), b = cam(), c = cam();
  s.put_cam(a);
  s.put_cam(b);
  EXPECT_GE(s.used_bytes(), empty + (400u << 10));
  EXPECT_THROW(s.put_cam(c), StoreFull);  // 3 x 200 KiB and the rest do not fit in 600 KiB
  EXPECT_EQ(s.cam_count(), 2);
  EXPECT_FALSE(s.cam(c.id));
  EXPECT_THROW(s.put_cams({cam()}), StoreFull);
  const CampaignRecord campaign = make_campaign();
  s.put_campaign(campaign);
  EXPECT_THROW(s.put_campaign_cams(campaign.id, {c}, {{0, c.id, "perturbation", json::object(), c.created_at, true}}),
               StoreFull);
  EXPECT_TRUE(s.campaign_cams(campaign.id).empty());

  EXPECT_EQ(s.delete_cam(a.id), CamDeletion::kDeleted);
  EXPECT_NO_THROW(s.put_cam(c));  // the deleted cam's room holds it
  EXPECT_EQ(s.cam_count(), 2);

  // A new job counts; its bookkeeping does not, so a job can always be recorded as failed.
  JobRecord j{new_ulid(), "sweep", "running", 0.5, now_rfc3339(), now_rfc3339(), json::object(), nullptr, nullptr};
  s.set_quota(0);
  s.put_job(j);
  s.set_quota(1);
  JobRecord k = j;
  k.id = new_ulid();
  EXPECT_THROW(s.put_job(k), StoreFull);
  EXPECT_THROW(s.update_job(j.id, "succeeded", 1.0, json{{"grid", "big"}}, nullptr), StoreFull);
  EXPECT_NO_THROW(s.update_job(j.id, "failed", 1.0, nullptr, json{{"code", "store_full"}}));
  EXPECT_EQ(s.job(j.id)->state, "failed");
  EXPECT_FALSE(s.job(k.id));
}

TEST_P(StoreContract, CampaignsRunsAndTheirCams) {
  Store& s = *store_;
  const json controller = {{"identification", "kalman"}, {"measurement_sd", 1e-4}};
  CampaignRecord c = make_campaign("rig A");
  s.put_campaign(c);
  EXPECT_FALSE(s.campaign(c.id)->calibration);
  EXPECT_TRUE(s.campaign(c.id)->controller.is_null());
  EXPECT_TRUE(s.set_campaign_controller(c.id, controller));
  EXPECT_EQ(s.campaign(c.id)->controller, controller);
  EXPECT_FALSE(s.set_campaign_controller(new_ulid(), controller));
  EXPECT_TRUE(s.set_campaign_controller(c.id, nullptr));
  EXPECT_TRUE(s.campaign(c.id)->controller.is_null());

  // Runs: oldest first, the reduction only when asked for, the model's prediction stored with them.
  RunRecord first = make_run(c.id);
  first.reduction = json{{"revolutions", 8}};
  first.reduced = true;
  s.put_run(first);
  RunRecord second = make_run(c.id);
  second.kind = "perturbation";
  second.hhc = json::array({json{{"harmonic", 3}}});
  s.put_run(second);
  RunRecord orphan = make_run(new_ulid());
  EXPECT_THROW(s.put_run(orphan), StoreError);  // no such campaign: nothing written
  RunRecord bad = make_run(c.id);
  bad.kind = "guess";
  EXPECT_THROW(s.put_run(bad), StoreError);
  EXPECT_EQ(s.campaign(c.id)->run_count, 2);
  auto runs = s.runs(c.id);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, first.id);
  EXPECT_TRUE(runs[0].reduced);
  EXPECT_TRUE(runs[0].reduction.is_null());  // not asked for
  EXPECT_FALSE(runs[1].reduced);
  EXPECT_EQ(runs[1].kind, "perturbation");
  EXPECT_EQ(runs[1].hhc, second.hhc);
  EXPECT_EQ(s.runs(c.id, true)[0].reduction["revolutions"], 8);
  EXPECT_EQ(s.runs(c.id, true)[0].vibration, first.vibration);
  const auto missing = s.runs_without_model();
  ASSERT_EQ(missing.size(), 2u);
  EXPECT_EQ(missing[0].campaign_id, c.id);
  const json model = {{"labels", {"ctx_s_4"}}, {"z", {0.25}}, {"j", 0.0625}, {"v", 0.25}};
  s.set_run_model(first.id, model);
  s.set_run_model(second.id, model);
  EXPECT_TRUE(s.runs_without_model().empty());
  EXPECT_EQ(s.runs(c.id)[1].model, model);

  // The campaign's cams: in order, appended, numbered on; a bad entry stores neither cam nor entry; an entry
  // outlives its deleted cam.
  CamRecord a = make_cam(), b = make_cam();
  b.threemf = "3mf";
  s.put_campaign_cams(c.id, {a, b},
                      {{0, a.id, "perturbation", json{{"component", "sine"}}, a.created_at, true},
                       {0, b.id, "perturbation", json{{"component", "cosine"}}, b.created_at, true}});
  CamRecord d = make_cam();
  s.put_campaign_cams(c.id, {d}, {{0, d.id, "single_step", json{{"hhc", json::array()}}, d.created_at, true}});
  CamRecord e = make_cam();
  EXPECT_THROW(s.put_campaign_cams(c.id, {e}, {{0, e.id, "guess", json::object(), e.created_at, true}}), StoreError);
  EXPECT_FALSE(s.cam(e.id));
  EXPECT_EQ(s.delete_cam(a.id), CamDeletion::kDeleted);
  const auto cams = s.campaign_cams(c.id);
  ASSERT_EQ(cams.size(), 3u);
  EXPECT_EQ(cams[0].cam_id, a.id);
  EXPECT_EQ(cams[1].cam_id, b.id);
  EXPECT_EQ(cams[2].cam_id, d.id);
  EXPECT_EQ(cams[0].position, 0);
  EXPECT_EQ(cams[2].position, 2);
  EXPECT_EQ(cams[1].detail["component"], "cosine");
  EXPECT_FALSE(cams[0].stored);
  EXPECT_TRUE(cams[1].stored);
  EXPECT_TRUE(cams[1].has_threemf);
  EXPECT_FALSE(cams[2].has_threemf);
  EXPECT_EQ(cams[2].kind, "single_step");
  EXPECT_TRUE(s.campaign_cams(new_ulid()).empty());
}

// The identified mass moment (schema 11): stored with the campaign as given (doubles to the last bit, the runs'
// ids in order), beside the controller settings; listed too; cleared with null; an unknown campaign is false.
TEST_P(StoreContract, ACampaignKeepsItsIdentifiedMassMoment) {
  Store& s = *store_;
  CampaignRecord c = make_campaign("rig M");
  s.put_campaign(c);
  EXPECT_TRUE(s.campaign(c.id)->mass_moment.is_null());
  const json controller = {{"identification", "rls"}};
  ASSERT_TRUE(s.set_campaign_controller(c.id, controller));
  const json mm = {{"status", "identified"},       {"estimate_kg_m", 0.1 + 0.2},  {"sd_kg_m", 1.0 / 3.0},
                   {"ci95_kg_m", 2.0 / 3.0},         {"dof", 15},                   {"entries", 16},
                   {"runs", json::array({new_ulid(), new_ulid()})}, {"identified_at", now_rfc3339()}};
  EXPECT_TRUE(s.set_campaign_mass_moment(c.id, mm));
  EXPECT_FALSE(s.set_campaign_mass_moment(new_ulid(), mm));
  const auto back = s.campaign(c.id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->mass_moment, mm);
  EXPECT_EQ(back->mass_moment.at("estimate_kg_m").get<double>(), 0.1 + 0.2);
  EXPECT_EQ(back->controller, controller);
  bool listed = false;
  for (const auto& l : s.list_campaigns(100, std::nullopt))
    if (l.id == c.id) listed = l.mass_moment == mm;
  EXPECT_TRUE(listed);
  const json undetermined = {{"status", "undetermined"}, {"reason", "no runs"}, {"runs", json::array()}};
  EXPECT_TRUE(s.set_campaign_mass_moment(c.id, undetermined));
  EXPECT_EQ(s.campaign(c.id)->mass_moment, undetermined);
  EXPECT_TRUE(s.set_campaign_mass_moment(c.id, nullptr));
  EXPECT_TRUE(s.campaign(c.id)->mass_moment.is_null());
}

TEST_P(StoreContract, CalibrationsAndAerofoilsAreUniqueByName) {
  Store& s = *store_;
  const json axes = {{"fx", {{"source", "table"}, {"points", json::array()}}}};
  CalibrationRecord cal{new_ulid(), "rig-a", now_rfc3339(), "balance as mounted", json{{"fx", "as posted"}}, axes};
  s.put_calibration(cal);
  CalibrationRecord again = cal;
  again.id = new_ulid();
  again.description = "other";
  EXPECT_THROW(s.put_calibration(again), StoreConflict);  // the name is taken: nothing written
  EXPECT_EQ(s.list_calibrations(10, std::nullopt).size(), 1u);
  EXPECT_EQ(s.calibration("rig-a")->axes, axes);
  EXPECT_EQ(s.calibration("rig-a")->description, "balance as mounted");
  EXPECT_TRUE(s.calibration("rig-a")->request.is_null());  // only when asked for
  EXPECT_EQ(s.calibration("rig-a", true)->request, cal.request);
  EXPECT_FALSE(s.calibration("rig-b"));
  EXPECT_FALSE(s.calibration("RIG-A"));  // names compare exactly

  CampaignRecord with = make_campaign();
  with.calibration = "rig-a";
  s.put_campaign(with);
  EXPECT_EQ(*s.campaign(with.id)->calibration, "rig-a");
  CampaignRecord dangling = make_campaign();
  dangling.calibration = "nowhere";
  EXPECT_THROW(s.put_campaign(dangling), StoreError);  // foreign key: no such calibration
  EXPECT_FALSE(s.campaign(dangling.id));

  const json summary = {{"tables", json::array({json{{"reynolds", 40000}}})}};
  AerofoilRecord a{new_ulid(), "n18", now_rfc3339(), "tunnel", json{{"format", "csv"}}, "! AeroDyn text\n", summary};
  s.put_aerofoil(a);
  AerofoilRecord dup = a;
  dup.id = new_ulid();
  dup.aerodyn = "other";
  EXPECT_THROW(s.put_aerofoil(dup), StoreConflict);
  EXPECT_EQ(s.aerofoil("n18")->aerodyn, a.aerodyn);  // the first one, unchanged
  EXPECT_TRUE(s.aerofoil("n18")->request.is_null());
  EXPECT_EQ(s.aerofoil("n18", true)->request, a.request);
  EXPECT_EQ(s.aerofoil("n18")->summary, summary);
  EXPECT_FALSE(s.aerofoil("n19"));
}

TEST_P(StoreContract, CamLabelsChangeNothingElse) {
  Store& s = *store_;
  CamRecord c = make_cam();
  c.threemf = "3mf";
  s.put_cam(c);
  EXPECT_EQ(s.cam(c.id)->label, "");
  EXPECT_TRUE(s.set_cam_label(c.id, std::string("baseline"), std::nullopt));
  EXPECT_TRUE(s.set_cam_label(c.id, std::nullopt, std::string("reprinted")));
  EXPECT_EQ(s.cam(c.id)->label, "baseline");
  EXPECT_EQ(s.cam(c.id)->notes, "reprinted");
  EXPECT_TRUE(s.set_cam_label(c.id, std::string(""), std::string("")));
  EXPECT_EQ(s.cam(c.id)->label, "");
  EXPECT_EQ(s.cam(c.id)->notes, "");
  EXPECT_FALSE(s.set_cam_label(new_ulid(), std::string("x"), std::nullopt));
  EXPECT_EQ(s.cam(c.id)->manifest, c.manifest);
  EXPECT_EQ(*s.cam_file(c.id, CamFile::kStl), c.stl);
  EXPECT_EQ(*s.cam_file(c.id, CamFile::kThreeMf), "3mf");
}

TEST_P(StoreContract, JobsAndTheirCounts) {
  Store& s = *store_;
  JobRecord j{new_ulid(), "sweep", "queued", 0, now_rfc3339(), now_rfc3339(), json{{"grid", 3}}, nullptr, nullptr};
  s.put_job(j);
  s.update_job(j.id, "running", 0.25, nullptr, nullptr);
  EXPECT_EQ(s.job(j.id)->state, "running");
  EXPECT_EQ(s.job(j.id)->progress, 0.25);
  const json result = {{"points", json::array({1.5, 2.5})}};
  s.update_job(j.id, "succeeded", 1.0, result, nullptr);
  const auto done = s.job(j.id);
  EXPECT_EQ(done->result, result);
  EXPECT_TRUE(done->error.is_null());
  EXPECT_EQ(done->request, j.request);
  EXPECT_EQ(done->kind, "sweep");
  JobRecord f = j;
  f.id = new_ulid();
  s.put_job(f);
  s.update_job(f.id, "failed", 0.5, nullptr, json{{"code", "too_much_work"}});
  EXPECT_EQ(s.job(f.id)->error["code"], "too_much_work");
  EXPECT_TRUE(s.job(f.id)->result.is_null());
  JobRecord bad = j;
  bad.id = new_ulid();
  bad.state = "pondering";
  EXPECT_THROW(s.put_job(bad), StoreError);
  EXPECT_FALSE(s.job(new_ulid()));
  const std::vector<std::pair<std::string, long long>> want = {
      {"queued", 0}, {"running", 0}, {"succeeded", 1}, {"failed", 1}, {"cancelled", 0}};
  EXPECT_EQ(s.job_counts(), want);
}

// U+0000 in a name: SQLite stores it as given; PostgreSQL text cannot hold it, so the write is refused (422
// invalid_value) and nothing stored -- never a shorter name.
TEST_P(StoreContract, ANulInANameIsKeptOrRefusedNeverCut) {
  Store& s = *store_;
  CampaignRecord c = make_campaign(std::string("rig\0A", 5));
  if (postgres()) {
    try {
      s.put_campaign(c);
      FAIL() << "stored";
    } catch (const api::OperationError& e) {
      EXPECT_EQ(e.refusal, api::Refusal::kUnprocessable);
      EXPECT_EQ(e.code, "invalid_value");
    }
    EXPECT_FALSE(s.campaign(c.id));
  } else {
    s.put_campaign(c);
    EXPECT_EQ(s.campaign(c.id)->name, c.name);
  }
  AerofoilRecord a{new_ulid(), "n18", now_rfc3339(), std::string("tun\0nel", 7), json::object(), "text", json::object()};
  if (postgres()) {
    EXPECT_THROW(s.put_aerofoil(a), api::OperationError);
    EXPECT_FALSE(s.aerofoil("n18"));
  } else {
    s.put_aerofoil(a);
    EXPECT_EQ(s.aerofoil("n18")->description, a.description);
  }
}

// What a restart does to jobs left queued or running: SQLite, whose one process owns the file, marks them
// failed (interrupted); PostgreSQL, shared by replicas, leaves them to the job queue's leases.
TEST_P(StoreContract, JobsLeftRunningOnReopen) {
  JobRecord j{new_ulid(), "sweep", "running", 0.5, now_rfc3339(), now_rfc3339(), json::object(), nullptr, nullptr};
  store_->put_job(j);
  store_.reset();
  auto again = open();
  if (postgres()) {
    EXPECT_EQ(again->interrupted_jobs(), 0);
    EXPECT_EQ(again->job(j.id)->state, "running");
  } else {
    EXPECT_EQ(again->interrupted_jobs(), 1);
    EXPECT_EQ(again->job(j.id)->state, "failed");
    EXPECT_EQ(again->job(j.id)->error["code"], "interrupted");
  }
}

// Several threads writing at once (on PostgreSQL two share one store, whose pool gives each a connection,
// and two have stores of their own, as other replicas would): every write is stored once, whole, and the
// entries appended to one campaign are numbered without gaps or repeats.
TEST_P(StoreContract, ConcurrentWritersLoseNothing) {
  constexpr int kThreads = 4, kEach = 8;
  const CampaignRecord campaign = make_campaign();
  store_->put_campaign(campaign);
  std::vector<std::unique_ptr<Store>> replicas;
  for (int t = 0; t < kThreads; ++t) replicas.push_back(postgres() && t >= 2 ? open() : nullptr);
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  std::vector<std::vector<std::string>> written(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Store& s = replicas[t] ? *replicas[t] : *store_;
      try {
        for (int i = 0; i < kEach; ++i) {
          CamRecord c = make_cam(4096, 100 * t + i);
          s.put_cam(c);
          CamRecord linked = make_cam(128, 1000 + 100 * t + i);
          s.put_campaign_cams(campaign.id, {linked}, {{0, linked.id, "perturbation", json{{"t", t}}, linked.created_at, true}});
          RunRecord r = make_run(campaign.id, c.id);
          s.put_run(r);
          written[t].push_back(c.id);
        }
      } catch (const std::exception& e) {
        ++failures;
        ADD_FAILURE() << "thread " << t << ": " << e.what();
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures, 0);
  Store& s = *store_;
  EXPECT_EQ(s.cam_count(), 2 * kThreads * kEach);
  EXPECT_EQ(s.campaign(campaign.id)->run_count, kThreads * kEach);
  const auto links = s.campaign_cams(campaign.id);
  ASSERT_EQ(links.size(), static_cast<std::size_t>(kThreads * kEach));
  for (std::size_t i = 0; i < links.size(); ++i) EXPECT_EQ(links[i].position, static_cast<long long>(i));
  for (int t = 0; t < kThreads; ++t) {
    for (std::size_t i = 0; i < written[t].size(); ++i) {
      EXPECT_EQ(*s.cam_file(written[t][i], CamFile::kStl), make_cam(4096, 100 * t + static_cast<unsigned>(i)).stl);
      std::string user;
      EXPECT_EQ(s.delete_cam(written[t][i], &user), CamDeletion::kInUse);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContract, ::testing::Values(Backend::kSqlite, Backend::kPostgres),
                         [](const auto& info) { return info.param == Backend::kSqlite ? "sqlite" : "postgresql"; });

// ---- PostgreSQL only ----

// Replicas started together on an empty database: one migrates (under the advisory lock), the others wait and
// find the schema current; nobody fails, and there is one schema.
TEST(PgStore, ReplicasStartingTogetherMigrateOnce) {
  const std::string uri = test::pg::fresh_database("race");
  constexpr int kReplicas = 6;
  std::vector<std::thread> threads;
  std::atomic<int> ready{0}, failures{0}, at_current{0};
  for (int i = 0; i < kReplicas; ++i) {
    threads.emplace_back([&] {
      ++ready;
      while (ready.load() < kReplicas) std::this_thread::yield();  // start as nearly together as threads can
      try {
        PgStore s(uri);
        if (s.schema_version() == Store::kSchemaVersion) ++at_current;
      } catch (const std::exception& e) {
        ++failures;
        ADD_FAILURE() << e.what();
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(at_current, kReplicas);
  pg::Connection db(uri);
  EXPECT_EQ(db.exec("SELECT count(*), max(version) FROM schema_version").int64(0, 0), 1);
  EXPECT_EQ(db.exec("SELECT max(version) FROM schema_version").int64(0, 0), Store::kSchemaVersion);
  EXPECT_EQ(db.exec("SELECT count(*) FROM pg_tables WHERE schemaname = current_schema() AND tablename = 'cams'").int64(0, 0), 1);
}

// The same migrations as SQLite's: the same tables and columns at the current version.
TEST(PgStore, SchemaHasTheSqliteStoresTablesAndColumns) {
  const std::string uri = test::pg::fresh_database("schema");
  PgStore pgs(uri);
  const auto dir = std::filesystem::temp_directory_path() / ("cyclo-schema-" + new_ulid());
  {
    SqliteStore lite(dir);
  }
  pg::Connection db(uri);
  pg::Result cols = db.exec(
      "SELECT table_name || '.' || column_name FROM information_schema.columns WHERE table_schema = current_schema() "
      "ORDER BY 1");
  std::set<std::string> pg_cols;
  for (int i = 0; i < cols.rows(); ++i) pg_cols.insert(cols.text(i, 0));
  // SQLite's, from its own catalogue.
  std::set<std::string> lite_cols;
  sqlite3* lite = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "cyclo.db").string().c_str(), &lite), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(lite,
                               "SELECT m.name || '.' || p.name FROM sqlite_master m JOIN pragma_table_info(m.name) p "
                               "WHERE m.type = 'table'",
                               -1, &st, nullptr),
            SQLITE_OK);
  while (sqlite3_step(st) == SQLITE_ROW) lite_cols.insert(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  sqlite3_close(lite);
  EXPECT_GT(lite_cols.size(), 50u);
  EXPECT_EQ(pg_cols, lite_cols);
  std::filesystem::remove_all(dir);
}

// The store's pool: a call waiting on a lock (here the quota's, held by another session) does not hold up the
// store's other calls, which run on other connections.
TEST(PgStore, ACallWaitingOnALockDoesNotHoldUpTheOthers) {
  const std::string uri = test::pg::fresh_database("pool");
  PgStore s(uri);
  s.set_quota(1u << 30);
  pg::Connection other(uri);
  pg::advisory_lock(other, PgStore::kQuotaLock);
  const CamRecord c = make_cam();
  std::thread writer([&] { s.put_cam(c); });  // waits for the quota's lock
  bool waiting = false;
  for (int i = 0; i < 1000 && !waiting; ++i) {
    waiting = other.exec("SELECT count(*) FROM pg_locks WHERE locktype = 'advisory' AND NOT granted").int64(0, 0) > 0;
    if (!waiting) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(waiting) << "the writer never waited for the lock";
  EXPECT_EQ(s.cam_count(), 0);  // answered while the writer waits
  EXPECT_FALSE(s.cam(c.id));
  pg::advisory_unlock(other, PgStore::kQuotaLock);
  writer.join();
  EXPECT_EQ(s.cam_count(), 1);
  EXPECT_LE(other.exec("SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid() "
                       "AND backend_type = 'client backend'")
                .int64(0, 0),
            PgStore::kConnections);
}

// A session the server ends (a restart, an administrator) is opened again at the next call.
TEST(PgStore, ReconnectsAfterTheServerEndsItsSession) {
  const std::string uri = test::pg::fresh_database("reconnect");
  PgStore s(uri);
  const CamRecord c = make_cam();
  s.put_cam(c);
  pg::Connection admin(uri);
  const char* const others =
      "FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid() AND backend_type = 'client backend'";
  const long long ended = admin.exec(std::string("SELECT count(pg_terminate_backend(pid)) ") + others).int64(0, 0);
  EXPECT_EQ(ended, 1);  // the store's one connection
  // pg_terminate_backend only signals: wait until the session is gone, so that the next call meets a dead one.
  for (int i = 0; i < 1000 && admin.exec(std::string("SELECT count(*) ") + others).int64(0, 0) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(admin.exec(std::string("SELECT count(*) ") + others).int64(0, 0), 0);
  EXPECT_EQ(s.cam_count(), 1);
  EXPECT_EQ(*s.cam_file(c.id, CamFile::kStl), c.stl);
  // What the store saw on its dead session, seen directly: the call fails as a lost connection (08006).
  pg::Connection raw(uri);
  const std::string pid = raw.exec("SELECT pg_backend_pid()").text(0, 0);
  admin.exec("SELECT pg_terminate_backend($1::int)", {pid});
  for (int i = 0; i < 1000 && admin.exec("SELECT count(*) FROM pg_stat_activity WHERE pid = $1::int", {pid}).int64(0, 0) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  try {
    raw.exec("SELECT 1");
    FAIL() << "a terminated session answered";
  } catch (const pg::Error& e) {
    EXPECT_TRUE(e.connection_lost()) << e.sqlstate() << " " << e.what();
  }
  EXPECT_FALSE(raw.ok());
}

// A database that cannot be reached (here: it stops accepting connections and its sessions are ended, as in a
// restart or an outage) makes a call fail as temporary (StoreUnavailable: 503 store_unavailable, Retry-After),
// not as an internal error; once it is back the same store answers again.
TEST(PgStore, AnUnreachableDatabaseIsUnavailableAndComesBack) {
  const std::string uri = test::pg::fresh_database("outage");
  const std::string name = uri.substr(uri.rfind('/') + 1);
  PgStore s(uri);
  const CamRecord c = make_cam();
  s.put_cam(c);
  pg::Connection admin(test::pg::cluster_uri());
  const std::string others = "FROM pg_stat_activity WHERE datname = '" + name + "' AND backend_type = 'client backend'";
  admin.exec("ALTER DATABASE \"" + name + "\" ALLOW_CONNECTIONS false");
  admin.exec("SELECT count(pg_terminate_backend(pid)) " + others);
  for (int i = 0; i < 1000 && admin.exec("SELECT count(*) " + others).int64(0, 0) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  try {
    s.cam_count();
    FAIL() << "a database refusing connections answered";
  } catch (const StoreUnavailable& e) {
    EXPECT_EQ(e.refusal, api::Refusal::kUnavailable);
    EXPECT_EQ(e.code, "store_unavailable");
    ASSERT_TRUE(e.retry_after_s.has_value());
    EXPECT_GT(*e.retry_after_s, 0);
  }
  admin.exec("ALTER DATABASE \"" + name + "\" ALLOW_CONNECTIONS true");
  EXPECT_EQ(s.cam_count(), 1);
  EXPECT_EQ(*s.cam_file(c.id, CamFile::kStl), c.stl);
}

// The service on a database that cannot be reached: /healthz answers 503 "unavailable" (a readiness probe takes
// the replica out), /livez 200 (a liveness probe does not restart it), a store call 503 store_unavailable with a
// Retry-After; when the database is back, /healthz is 200 again.
TEST(PgStore, TheServiceIsNotReadyButAliveWhileItsDatabaseIsDown) {
  const std::string uri = test::pg::fresh_database("health");
  const std::string name = uri.substr(uri.rfind('/') + 1);
  const auto dir = std::filesystem::temp_directory_path() / ("cyclo-health-" + new_ulid());
  Config config;
  config.data_dir = dir.string();
  config.database = uri;
  config.port = 0;
  config.threads = 2;
  Service service(config);
  const int port = service.bind();
  std::thread server([&] { service.serve(); });
  const std::string up = test_http::http_get(port, "/healthz");
  pg::Connection admin(test::pg::cluster_uri());
  const std::string others = "FROM pg_stat_activity WHERE datname = '" + name + "' AND backend_type = 'client backend'";
  admin.exec("ALTER DATABASE \"" + name + "\" ALLOW_CONNECTIONS false");
  admin.exec("SELECT count(pg_terminate_backend(pid)) " + others);
  for (int i = 0; i < 1000 && admin.exec("SELECT count(*) " + others).int64(0, 0) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::string down = test_http::http_get(port, "/healthz");
  const std::string live = test_http::http_get(port, "/livez");
  const std::string cams = test_http::http_get(port, "/v1/cams");
  admin.exec("ALTER DATABASE \"" + name + "\" ALLOW_CONNECTIONS true");
  const std::string back = test_http::http_get(port, "/healthz");
  service.stop();
  server.join();
  std::filesystem::remove_all(dir);
  EXPECT_EQ(up.rfind("HTTP/1.1 200", 0), 0u) << up;
  EXPECT_EQ(down.rfind("HTTP/1.1 503", 0), 0u) << down;
  EXPECT_NE(down.find("\"status\":\"unavailable\""), std::string::npos) << down;
  EXPECT_NE(down.find("Retry-After: 5"), std::string::npos) << down;
  EXPECT_EQ(live.rfind("HTTP/1.1 200", 0), 0u) << live;
  EXPECT_EQ(cams.rfind("HTTP/1.1 503", 0), 0u) << cams;
  EXPECT_NE(cams.find("store_unavailable"), std::string::npos) << cams;
  EXPECT_NE(cams.find("Retry-After: 5"), std::string::npos) << cams;
  EXPECT_EQ(back.rfind("HTTP/1.1 200", 0), 0u) << back;
}

// Errors name the database without its password; a wrong --database value is refused before anything opens.
TEST(PgStore, ThePasswordNeverReachesAnError) {
  const std::string secret = "n0t-in-logs";
  const std::string base = test::pg::cluster_uri();  // postgresql://postgres@127.0.0.1:PORT/postgres
  std::string uri = base.substr(0, base.rfind('/') + 1) + "no_such_database";
  uri.insert(uri.find('@'), ":" + secret);
  try {
    open_store(uri, {});
    FAIL() << "opened a database that does not exist";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find(secret), std::string::npos) << what;
    EXPECT_NE(what.find("postgres:***@127.0.0.1"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_database"), std::string::npos) << what;
  }
  std::string why;
  EXPECT_FALSE(valid_database("postgresql://u:" + secret + "@h/db?sslmod=off", &why));
  EXPECT_EQ(why.find(secret), std::string::npos) << why;
  EXPECT_FALSE(valid_database("mysql://u:" + secret + "@h/db", &why));
  EXPECT_EQ(why.find(secret), std::string::npos) << why;
  EXPECT_NE(why.find("expected sqlite:PATH or a PostgreSQL URI"), std::string::npos) << why;
  EXPECT_FALSE(valid_database("sqlite:", &why));
  EXPECT_TRUE(valid_database("", &why));
  EXPECT_TRUE(valid_database("sqlite:/tmp/x.db", &why));
  EXPECT_TRUE(valid_database("postgres://h/db", &why));
  const auto store = open_store(test::pg::fresh_database("location"), {});
  EXPECT_EQ(store->location().find(secret), std::string::npos);
  EXPECT_EQ(store->backend(), "postgresql");
}

}  // namespace
}  // namespace cyclo::service
