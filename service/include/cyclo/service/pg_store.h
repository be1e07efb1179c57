// The PostgreSQL store (--database postgresql://...): the same tables, schema versions and semantics as the
// SQLite one (sqlite_store.h), in a database that several service replicas share.
//
// Schema: the same migrations 1..kSchemaVersion, written for PostgreSQL (BLOB is bytea, REAL double
// precision; ids are TEXT COLLATE "C", so that ULIDs sort by their bytes as in SQLite). Each migration runs in
// its own transaction, and the whole run holds the session advisory lock kMigrationLock: replicas started at
// once on an empty database wait for the first, which migrates, and then find nothing to do.
//
// Cam files are bytea columns of the cam's row (STL, 3MF, DXF, SVGs), sent and read as bytes: a cam is
// written in one transaction and read back byte for byte; there is no shared directory.
//
// Jobs: opening does not mark queued or running jobs "interrupted" (another replica may be running them;
// the job queue's leases decide which are dead), so interrupted_jobs() is 0.
//
// Quota: used_bytes() is the bytes of the values the store's rows hold: octet_length of every text and
// bytea column of every table of the schema but schema_version, summed (files uncompressed, as in a cam's
// download). Not the tables' size on disk (pg_total_relation_size), which PostgreSQL gives back only by
// VACUUM FULL: with the rows' bytes, deleting cams makes room at once, as in SQLite. A counted write takes the
// transaction advisory lock kQuotaLock, measures and writes in one transaction, so two replicas cannot both
// pass the quota with the last free bytes. A full disk on the server (SQLSTATE 53100) is StoreFull too.
//
// Errors: a unique violation (23505) is StoreConflict, any other refusal StoreError, with the server's message
// (never the password). A call whose connection broke (the server restarted) connects again and runs once more,
// and so does one that met a deadlock or a serialisation failure (the server rolled it back).
// One difference from SQLite: PostgreSQL text cannot hold U+0000, so a name or description holding it is
// refused (api::OperationError, 422 invalid_value) and nothing is stored; SQLite stores it. (The JSON columns
// hold JSON text, where U+0000 is written \u0000.)
//
// Thread-safe: a pool of up to kConnections connections, opened as calls need them; each call (whole
// transactions) has one to itself.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cyclo/service/pg.h"
#include "cyclo/service/store.h"

namespace cyclo::service {

class PgStore final : public Store {
 public:
  /// Advisory lock keys the store takes (the job queue uses others).
  static constexpr long long kMigrationLock = 0x6379636c6f0001;  // "cyclo" 1
  static constexpr long long kQuotaLock = 0x6379636c6f0002;      // "cyclo" 2
  /// Connections a store opens at most (on demand): calls beyond that many at once wait for one.
  static constexpr int kConnections = 4;

  /// Connects and migrates; throws StoreError (the password never in its message).
  explicit PgStore(const std::string& uri);
  ~PgStore() override;

  std::string backend() const override { return "postgresql"; }
  std::string location() const override { return redacted_; }
  int interrupted_jobs() const override { return 0; }
  int schema_version() override;

  void set_quota(std::size_t bytes) override;
  /// The bytes of the values in the store's rows (see above).
  std::size_t used_bytes() override;

  void put_cam(const CamRecord& cam) override;
  std::optional<CamSummary> cam(const std::string& id) override;
  std::optional<std::string> cam_file(const std::string& id, CamFile which) override;
  std::vector<CamSummary> list_cams(int limit, const std::optional<std::string>& before) override;
  long long cam_count() override;
  bool set_cam_label(const std::string& id, const std::optional<std::string>& label,
                     const std::optional<std::string>& notes) override;
  void put_cams(const std::vector<CamRecord>& cams) override;
  void put_campaign_cams(const std::string& campaign_id, const std::vector<CamRecord>& cams,
                         const std::vector<CampaignCamRecord>& links) override;
  std::vector<CampaignCamRecord> campaign_cams(const std::string& campaign_id) override;
  CamDeletion delete_cam(const std::string& id, std::string* user = nullptr) override;

  void put_campaign(const CampaignRecord& campaign) override;
  bool set_campaign_controller(const std::string& id, const json& controller) override;
  bool set_campaign_mass_moment(const std::string& id, const json& mass_moment) override;
  std::optional<CampaignRecord> campaign(const std::string& id) override;
  std::vector<CampaignRecord> list_campaigns(int limit, const std::optional<std::string>& before) override;
  void put_run(const RunRecord& run) override;
  bool delete_run(const std::string& campaign_id, const std::string& run_id) override;
  std::vector<RunRecord> runs(const std::string& campaign_id, bool with_reduction = false) override;
  std::vector<RunRecord> runs_without_model() override;
  void set_run_model(const std::string& run_id, const json& model) override;

  void put_calibration(const CalibrationRecord& calibration) override;
  std::optional<CalibrationRecord> calibration(const std::string& name, bool with_request = false) override;
  std::vector<CalibrationRecord> list_calibrations(int limit, const std::optional<std::string>& before) override;

  void put_aerofoil(const AerofoilRecord& aerofoil) override;
  std::optional<AerofoilRecord> aerofoil(const std::string& name, bool with_request = false) override;
  std::vector<AerofoilRecord> list_aerofoils(int limit, const std::optional<std::string>& before) override;

  void put_job(const JobRecord& job) override;
  void update_job(const std::string& id, const std::string& state, double progress, const json& result,
                  const json& error) override;
  std::optional<JobRecord> job(const std::string& id) override;
  std::vector<std::pair<std::string, long long>> job_counts() override;

 private:
  /// Runs body(connection) on a live connection of the pool, with PostgreSQL's errors as the store's.
  template <class F>
  auto run(F&& body);
  std::unique_ptr<pg::Connection> acquire();
  void release(std::unique_ptr<pg::Connection> c);
  void migrate(pg::Connection& db);
  void prepare_usage_query(pg::Connection& db);
  std::size_t measure(pg::Connection& db);
  /// In a transaction: takes kQuotaLock and throws StoreFull when `incoming` more bytes would pass the quota.
  void check_quota(pg::Connection& db, std::size_t incoming);
  void insert_cam(pg::Connection& db, const CamRecord& cam);

  std::string uri_, redacted_;
  std::string usage_sql_;  ///< the sum of the rows' bytes, built from the schema after migrating
  std::atomic<std::size_t> quota_{0};
  std::mutex mu_;
  std::condition_variable free_;
  std::vector<std::unique_ptr<pg::Connection>> idle_;  ///< the pool's connections not in use
  int open_ = 0;                                       ///< connections open, in use or idle
};

}  // namespace cyclo::service
